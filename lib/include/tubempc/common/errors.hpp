// Typed exceptions of tubempc. Every message names the argument and the sizes or values
// involved, so that a user can fix the input without reading the source.
#pragma once

#include <stdexcept>
#include <string>

namespace tubempc {

// Base of every error the library throws on bad input or an unmet precondition.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Matrix or vector sizes that do not fit together.
class DimensionError : public Error {
 public:
  using Error::Error;
};

// A value out of its domain: NaN/Inf, a negative weight, an inverted interval, ...
class InvalidValueError : public Error {
 public:
  using Error::Error;
};

// (A, B) has an uncontrollable mode with |lambda| >= 1, or the Riccati iteration failed.
class NotStabilizableError : public Error {
 public:
  using Error::Error;
};

// A matrix that must be Schur stable (spectral radius < 1) is not.
class NotSchurError : public Error {
 public:
  using Error::Error;
};

// A set that must be non-empty, bounded or full-dimensional is not.
class DegenerateSetError : public Error {
 public:
  using Error::Error;
};

// A problem that double precision cannot solve reliably (its condition number is stated),
// refused before the work.
class IllConditionedError : public Error {
 public:
  using Error::Error;
};

// An iterative computation stopped without meeting its tolerance.
class ConvergenceError : public Error {
 public:
  using Error::Error;
};

// A scenario or data file with a bad key or value; the message carries the key's path.
class ScenarioError : public Error {
 public:
  using Error::Error;
};

// A computation whose estimated memory or work is above a documented limit; the message gives
// the estimate, the limit and the option that raises it.
class ResourceLimitError : public Error {
 public:
  using Error::Error;
};

// An output that could not be written (a full disk, a read-only folder): not the input's fault,
// so the CLI exits 1 for it (2 for every other Error). Catch it before Error.
class IoError : public Error {
 public:
  using Error::Error;
};

}  // namespace tubempc
