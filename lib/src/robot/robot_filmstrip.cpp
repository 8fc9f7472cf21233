#include "tubempc/robot/robot_filmstrip.hpp"

#include <cmath>
#include <sstream>

#include "tubempc/common/errors.hpp"
#include "tubempc/gait/support_polygon.hpp"
#include "tubempc/io/files.hpp"

namespace tubempc {

void write_robot_filmstrip(ReportBuilder& rb, const std::string& name, const std::vector<HumanoidFrame>& frames,
                           const Eigen::Vector2d& half, const std::string& title_in, const FilmstripPush* push,
                           const PlanePlan* plan) {
  if (frames.empty()) throw InvalidValueError("write_robot_filmstrip: no frames");
  std::string title;  // gnuplot's single-quoted string: a quote is doubled
  for (char ch : title_in) title += ch == '\'' ? std::string("''") : std::string(1, ch);
  std::ostringstream links, soles, points, support, planned;
  links.precision(6);
  soles.precision(6);
  points.precision(6);
  support.precision(6);
  planned.precision(6);
  support << "# t,x,y: the true support polygon of each frame (the hull of the loaded soles), closed, blocks separated by blank lines\n";
  Sole sole;
  sole.half_length = half.x();
  sole.half_width = half.y();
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
    std::vector<Eigen::Vector2d> corners;
    for (int s = 0; s < 2; ++s) {
      if (f.loaded[s]) {
        const Contact c{s == 0 ? Foot::kLeft : Foot::kRight, f.sole_center[s].x(), f.sole_center[s].y(), 0.0, f.sole_yaw[s]};
        for (const Eigen::Vector2d& v : sole_polygon(c, sole).vertices) corners.push_back(v);
      }
      const double c = std::cos(f.sole_yaw[s]), sn = std::sin(f.sole_yaw[s]);
      const double corner[5][2] = {{1, 1}, {-1, 1}, {-1, -1}, {1, -1}, {1, 1}};
      for (const auto& k : corner) {
        const double lx = k[0] * half.x(), ly = k[1] * half.y();
        soles << f.t << "," << f.sole_center[s].x() + c * lx - sn * ly << "," << f.sole_center[s].y() + sn * lx + c * ly << ","
              << (f.loaded[s] ? 1 : 0) << "\n";
      }
      soles << "\n\n";
    }
    if (!corners.empty()) {
      const ConvexPolygon hull = convex_hull(corners);
      for (size_t i = 0; i <= hull.vertices.size(); ++i) {
        const Eigen::Vector2d& v = hull.vertices[i % hull.vertices.size()];
        support << f.t << "," << v.x() << "," << v.y() << "\n";
      }
      support << "\n\n";
    }
    points << f.t << "," << f.com.x() << "," << f.com.y() << "," << f.com.z() << "," << f.zmp.x() << "," << f.zmp.y() << "\n";
  }
  rb.write(name + "_links.csv", links.str());
  rb.write(name + "_soles.csv", soles.str());
  rb.write(name + "_points.csv", points.str());
  rb.write(name + "_support.csv", support.str());
  if (plan) {
    planned << "# contact,x,y: the plan's footprints (the robot's sole at each planned contact), closed, blocks separated by blank lines\n";
    for (size_t i = 0; i < plan->contacts.size(); ++i) {
      const ConvexPolygon p = sole_polygon(plan->contacts[i], sole);
      for (size_t j = 0; j <= p.vertices.size(); ++j)
        planned << i << "," << p.vertices[j % p.vertices.size()].x() << "," << p.vertices[j % p.vertices.size()].y() << "\n";
      planned << "\n\n";
    }
    rb.write(name + "_plan.csv", planned.str());
  }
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
  side << "set title '" << title << ": side view (colour: time)' noenhanced\n" << arrow_side
       << "set palette defined (0 '#1f77b4', 1 '#ff7f0e', 2 '#2ca02c')\nset cblabel 't [s]'\n"
       << "set xrange [" << xmin - pad << ":" << xmax + pad << "]\nset yrange [0:1.9]\nset size ratio -1\n"
       << "set xlabel 'x [m]'\nset ylabel 'z [m]'\n"
       << "plot '" << name << "_links.csv' every ::1 using 2:4:5:7:1 with vectors nohead lw 1.2 lc palette title 'links', \\\n"
       << "     '" << name << "_points.csv' every ::1 using 2:4 with points pt 7 ps 0.6 lc rgb 'black' title 'CoM'\n";
  top << "set title '" << title << ": top view' noenhanced\n" << arrow_top
      << "set xrange [" << xmin - pad << ":" << xmax + pad << "]\nset yrange [" << ymin - pad << ":" << ymax + pad << "]\n"
      << "set size ratio -1\nset xlabel 'x [m]'\nset ylabel 'y [m]'\n"
      << "plot " << (plan ? "'" + name + "_plan.csv' using 2:3 with lines dt 3 lw 1.2 lc rgb '#1f77b4' title 'planned contact', \\\n     " : std::string())
      << "'" << name << "_support.csv' using 2:3 with lines lw 1 lc rgb '#2ca02c' title 'support polygon (loaded soles)', \\\n"
      << "     '" << name << "_soles.csv' using 2:($4 > 0 ? $3 : 1/0) with lines lw 2 lc rgb '#444444' title 'loaded sole', \\\n"
      << "     '" << name << "_soles.csv' using 2:($4 > 0 ? 1/0 : $3) with lines dt 2 lc rgb '#999999' title 'foot in the air', \\\n"
      << "     '" << name << "_points.csv' every ::1 using 2:3 with points pt 7 ps 0.6 lc rgb 'black' title 'CoM', \\\n"
      << "     '" << name << "_points.csv' every ::1 using 5:6 with points pt 2 ps 0.8 lc rgb 'red' title 'measured ZMP'\n";
  rb.plot(name + "_side", side.str());
  rb.plot(name + "_top", top.str());
}

}  // namespace tubempc
