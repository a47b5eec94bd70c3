#include "hw/sim/map.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace fovea::sim {

namespace {

cv::Scalar bgr(const Color& c) { return {c[0] * 255, c[1] * 255, c[2] * 255}; }

}  // namespace

cv::Mat draw_map(const World& world, const std::vector<BasePose>& robot_path, double until, double px_per_m) {
  const Scenario& s = world.scenario();
  Vec2 lo = Vec2::Constant(INFINITY), hi = Vec2::Constant(-INFINITY);
  auto grow = [&](const Vec2& p) { lo = lo.cwiseMin(p), hi = hi.cwiseMax(p); };
  for (const auto& r : s.rooms) grow(r.min), grow(r.max);
  for (const auto& w : s.walls) grow(w.a), grow(w.b);
  for (const auto& o : s.objects) grow(o.pos);
  for (const auto& p : s.persons)
    for (const auto& q : p.path) grow(q);
  for (const auto& p : robot_path) grow(Vec2(p.x, p.y));
  grow(Vec2(s.start.x, s.start.y));
  lo -= Vec2::Constant(0.5);
  hi += Vec2::Constant(0.5);
  // Keep the picture small: at most 1000 pixels a side.
  double scale = std::min(px_per_m, 1000.0 / std::max(hi.x() - lo.x(), hi.y() - lo.y()));
  int W = static_cast<int>(std::ceil((hi.x() - lo.x()) * scale)),
      H = static_cast<int>(std::ceil((hi.y() - lo.y()) * scale));
  auto px = [&](double x, double y) {  // world y up, image rows down
    return cv::Point(static_cast<int>(std::lround((x - lo.x()) * scale)),
                     static_cast<int>(std::lround((hi.y() - y) * scale)));
  };
  auto len = [&](double m) { return std::max(1, static_cast<int>(std::lround(m * scale))); };
  cv::Mat img(H, W, CV_8UC3, cv::Scalar(250, 250, 250));
  for (const auto& r : s.rooms)
    cv::rectangle(img, px(r.min.x(), r.min.y()), px(r.max.x(), r.max.y()), bgr(r.floor), cv::FILLED);
  // A 1 m grid.
  for (double x = std::ceil(lo.x()); x <= hi.x(); x += 1)
    cv::line(img, px(x, lo.y()), px(x, hi.y()), cv::Scalar(225, 225, 225), 1);
  for (double y = std::ceil(lo.y()); y <= hi.y(); y += 1)
    cv::line(img, px(lo.x(), y), px(hi.x(), y), cv::Scalar(225, 225, 225), 1);
  for (const auto& w : s.walls)
    cv::line(img, px(w.a.x(), w.a.y()), px(w.b.x(), w.b.y()), cv::Scalar(60, 60, 60), len(w.thickness) + 1);
  for (size_t i = 0; i < s.objects.size(); ++i) {
    const Object& o = s.objects[i];
    auto at = world.object_at(i, until);
    if (!at) continue;
    if (o.type == "ball" || o.type == "cylinder" || o.type == "trashcan" || o.type == "bottle") {
      cv::circle(img, px(at->x(), at->y()), len(o.size.x() / 2), bgr(o.color), cv::FILLED, cv::LINE_AA);
      cv::circle(img, px(at->x(), at->y()), len(o.size.x() / 2), cv::Scalar(40, 40, 40), 1, cv::LINE_AA);
    } else {
      cv::RotatedRect rr(px(at->x(), at->y()),
                         cv::Size2f(static_cast<float>(o.size.x() * scale), static_cast<float>(o.size.y() * scale)),
                         static_cast<float>(-o.yaw * 180 / M_PI));
      cv::Point2f c[4];
      rr.points(c);
      std::vector<cv::Point> poly(c, c + 4);
      cv::fillConvexPoly(img, poly, bgr(o.color), cv::LINE_AA);
      cv::polylines(img, poly, true, cv::Scalar(40, 40, 40), 1, cv::LINE_AA);
    }
  }
  for (const auto& l : s.lights) {
    cv::Point c = px(l.pos.x(), l.pos.y());
    if (l.kind == Light::Kind::lamp) {
      cv::circle(img, c, 5, cv::Scalar(0, 200, 255), cv::FILLED, cv::LINE_AA);
    } else {
      Vec2 side(-l.normal.y(), l.normal.x());
      Vec2 a = Vec2(l.pos.x(), l.pos.y()) + side * l.width / 2, b = Vec2(l.pos.x(), l.pos.y()) - side * l.width / 2;
      cv::line(img, px(a.x(), a.y()), px(b.x(), b.y()), cv::Scalar(255, 220, 120), 4);
    }
  }
  for (size_t i = 0; i < s.persons.size(); ++i) {
    std::vector<cv::Point> pts;
    double step = std::max(0.05, until / 2000);
    for (double t = s.persons[i].enter; t <= until; t += step)
      if (auto pp = world.person_at(i, t)) pts.push_back(px(pp->pos.x(), pp->pos.y()));
    if (pts.empty()) continue;
    cv::Scalar c = bgr(s.persons[i].shirt.front());
    cv::polylines(img, pts, false, c, 2, cv::LINE_AA);
    cv::circle(img, pts.front(), 4, c, 1, cv::LINE_AA);
    cv::circle(img, pts.back(), len(0.2), c, cv::FILLED, cv::LINE_AA);
  }
  const double r = s.robot.footprint_radius;
  auto robot = [&](const BasePose& p, bool filled) {
    cv::Point c = px(p.x, p.y);
    cv::circle(img, c, len(r), cv::Scalar(30, 30, 200), filled ? cv::FILLED : 2, cv::LINE_AA);
    cv::line(img, c, px(p.x + r * 1.6 * std::cos(p.heading), p.y + r * 1.6 * std::sin(p.heading)), cv::Scalar(0, 0, 0),
             2, cv::LINE_AA);
  };
  BasePose start = s.start;
  robot(start, false);
  if (!robot_path.empty()) {
    std::vector<cv::Point> pts;
    for (const auto& p : robot_path) pts.push_back(px(p.x, p.y));
    cv::polylines(img, pts, false, cv::Scalar(30, 30, 200), 2, cv::LINE_AA);
    robot(robot_path.back(), true);
  }
  return img;
}

}  // namespace fovea::sim
