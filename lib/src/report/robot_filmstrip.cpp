#include "tubempc/report/robot_filmstrip.hpp"

#include <cmath>
#include <sstream>

#include "tubempc/common/errors.hpp"
#include "tubempc/io/files.hpp"

namespace tubempc {

void write_robot_filmstrip(ReportBuilder& rb, const std::string& name, const std::vector<HumanoidFrame>& frames,
                           const Eigen::Vector2d& half, const std::string& title_in, const FilmstripPush* push) {
  if (frames.empty()) throw InvalidValueError("write_robot_filmstrip: no frames");
  std::string title;  // gnuplot's single-quoted string: a quote is doubled
  for (char ch : title_in) title += ch == '\'' ? std::string("''") : std::string(1, ch);
  std::ostringstream links, soles, points;
  links.precision(6);
  soles.precision(6);
  points.precision(6);
  links << "t,x1,y1,z1,dx,dy,dz\n";
  points << "t,com_x,com_y,com_z,zmp_x,zmp_y\n";
  soles << "# t,x,y,loaded: each sole a closed polygon, blocks separated by blank lines\n";
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  for (const HumanoidFrame& f : frames) {
    for (const auto& [p, q] : f.links) {
      links << f.t << "," << p.x() << "," << p.y() << "," << p.z() << "," << q.x() - p.x() << "," << q.y() - p.y() << ","
            << q.z() - p.z() << "\n";
      xmin = std::min({xmin, p.x(), q.x()});
      xmax = std::max({xmax, p.x(), q.x()});
      ymin = std::min({ymin, p.y(), q.y()});
      ymax = std::max({ymax, p.y(), q.y()});
    }
    for (int s = 0; s < 2; ++s) {
      const double c = std::cos(f.sole_yaw[s]), sn = std::sin(f.sole_yaw[s]);
      const double corner[5][2] = {{1, 1}, {-1, 1}, {-1, -1}, {1, -1}, {1, 1}};
      for (const auto& k : corner) {
        const double lx = k[0] * half.x(), ly = k[1] * half.y();
        soles << f.t << "," << f.sole_center[s].x() + c * lx - sn * ly << "," << f.sole_center[s].y() + sn * lx + c * ly << ","
              << (f.loaded[s] ? 1 : 0) << "\n";
      }
      soles << "\n\n";
    }
    points << f.t << "," << f.com.x() << "," << f.com.y() << "," << f.com.z() << "," << f.zmp.x() << "," << f.zmp.y() << "\n";
  }
  rb.write(name + "_links.csv", links.str());
  rb.write(name + "_soles.csv", soles.str());
  rb.write(name + "_points.csv", points.str());
  const double pad = 0.2;
  std::ostringstream side, top;
  side.precision(4);
  top.precision(4);
  // The push: an arrow at the CoM of the frame nearest its start, along its direction.
  std::string arrow_side, arrow_top;
  if (push) {
    const HumanoidFrame* at = &frames.front();
    for (const HumanoidFrame& f : frames)
      if (std::abs(f.t - push->t) < std::abs(at->t - push->t)) at = &f;
    const Eigen::Vector2d d = push->direction.normalized() * 0.25;
    std::ostringstream as, at_;
    as.precision(5);
    at_.precision(5);
    as << "set arrow 1 from " << at->com.x() - d.x() << "," << at->com.z() + 0.3 << " to " << at->com.x() << "," << at->com.z() + 0.3
       << " lw 3 lc rgb 'red' front\nset label 1 'push at " << push->t << " s' at " << at->com.x() - d.x() << "," << at->com.z() + 0.36
       << " tc rgb 'red' front noenhanced\n";
    at_ << "set arrow 1 from " << at->com.x() - d.x() << "," << at->com.y() - d.y() << " to " << at->com.x() << "," << at->com.y()
        << " lw 3 lc rgb 'red' front\nset label 1 'push at " << push->t << " s' at " << at->com.x() - d.x() << ","
        << at->com.y() - d.y() - 0.06 << " tc rgb 'red' front noenhanced\n";
    arrow_side = d.x() != 0.0 ? as.str() : std::string();  // a lateral push is not drawn in the side view
    arrow_top = at_.str();
  }
  side << "set title '" << title << ": side view, the links every frame (colour: time)' noenhanced\n" << arrow_side
       << "set palette defined (0 '#1f77b4', 1 '#ff7f0e', 2 '#2ca02c')\nset cblabel 't [s]'\n"
       << "set xrange [" << xmin - pad << ":" << xmax + pad << "]\nset yrange [0:1.9]\nset size ratio -1\n"
       << "set xlabel 'x [m]'\nset ylabel 'z [m]'\n"
       << "plot '" << name << "_links.csv' every ::1 using 2:4:5:7:1 with vectors nohead lw 1.2 lc palette title 'links', \\\n"
       << "     '" << name << "_points.csv' every ::1 using 2:4 with points pt 7 ps 0.6 lc rgb 'black' title 'CoM'\n";
  top << "set title '" << title << ": top view, the soles (solid: loaded), CoM and measured ZMP' noenhanced\n" << arrow_top
      << "set xrange [" << xmin - pad << ":" << xmax + pad << "]\nset yrange [" << ymin - pad << ":" << ymax + pad << "]\n"
      << "set size ratio -1\nset xlabel 'x [m]'\nset ylabel 'y [m]'\n"
      << "plot '" << name << "_soles.csv' using 2:($4 > 0 ? $3 : 1/0) with lines lw 2 lc rgb '#444444' title 'loaded sole', \\\n"
      << "     '" << name << "_soles.csv' using 2:($4 > 0 ? 1/0 : $3) with lines dt 2 lc rgb '#999999' title 'foot in the air', \\\n"
      << "     '" << name << "_points.csv' every ::1 using 2:3 with points pt 7 ps 0.6 lc rgb 'black' title 'CoM', \\\n"
      << "     '" << name << "_points.csv' every ::1 using 5:6 with points pt 2 ps 0.8 lc rgb 'red' title 'measured ZMP'\n";
  rb.plot(name + "_side", side.str());
  rb.plot(name + "_top", top.str());
}

}  // namespace tubempc
