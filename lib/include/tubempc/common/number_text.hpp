// number_text(v): the shortest decimal text that reads back (strtod) as exactly v, as error
// messages quote a value: 12 -> "12", 0.1 -> "0.1", -1e-7 -> "-1e-07", and "nan", "inf",
// "-inf". std::to_string prints six fixed decimals, so -1e-7 read "-0.000000" and 1e13
// "10000000000000.000000": the messages quoted a value the user did not write.
#pragma once

#include <string>

namespace tubempc {

std::string number_text(double v);

}  // namespace tubempc
