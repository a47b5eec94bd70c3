#include "tools/golden.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "engine/diagnostic.hpp"

namespace fovea::cli {

namespace fs = std::filesystem;

namespace {

bool is_image(const fs::path& p) {
  static const std::set<std::string> exts{".png", ".jpg", ".jpeg", ".bmp", ".ppm", ".pgm", ".tif", ".tiff"};
  auto e = p.extension().string();
  for (auto& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return exts.contains(e);
}

std::vector<std::string> read_lines(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

std::string short_dump(const json& j) {
  std::string s = j.dump();
  return s.size() > 120 ? s.substr(0, 117) + "..." : s;
}

// Walks both values; records "pointer: expected X, got Y" for each difference.
void diff_json(const json& e, const json& a, const std::string& ptr, double tol, std::vector<std::string>& out) {
  if (e.is_number() && a.is_number() && (e.is_number_float() || a.is_number_float())) {
    double d = std::abs(e.get<double>() - a.get<double>());
    if (!(d <= tol))
      out.push_back((ptr.empty() ? "/" : ptr) + ": expected " + e.dump() + ", got " + a.dump() + " (tolerance " +
                    json(tol).dump() + ")");
    return;
  }
  if (e.type() != a.type() && !(e.is_number() && a.is_number())) {
    out.push_back((ptr.empty() ? "/" : ptr) + ": expected " + short_dump(e) + ", got " + short_dump(a));
    return;
  }
  if (e.is_object()) {
    for (const auto& [k, v] : e.items()) {
      if (!a.contains(k)) out.push_back(ptr + "/" + pointer_escape(k) + ": missing (expected " + short_dump(v) + ")");
      else diff_json(v, a[k], ptr + "/" + pointer_escape(k), tol, out);
    }
    for (const auto& [k, v] : a.items())
      if (!e.contains(k)) out.push_back(ptr + "/" + pointer_escape(k) + ": unexpected " + short_dump(v));
  } else if (e.is_array()) {
    if (e.size() != a.size())
      out.push_back((ptr.empty() ? "/" : ptr) + ": expected " + std::to_string(e.size()) + " elements, got " +
                    std::to_string(a.size()));
    for (size_t i = 0; i < std::min(e.size(), a.size()); ++i) diff_json(e[i], a[i], ptr + "/" + std::to_string(i), tol, out);
  } else if (e != a) {
    out.push_back((ptr.empty() ? "/" : ptr) + ": expected " + short_dump(e) + ", got " + short_dump(a));
  }
}

}  // namespace

std::vector<std::string> compare_jsonl(const fs::path& expected, const fs::path& actual, const std::string& name,
                                       const Tolerances& tol) {
  std::vector<std::string> out;
  auto el = read_lines(expected), al = read_lines(actual);
  for (size_t i = 0; i < std::max(el.size(), al.size()) && static_cast<int>(out.size()) < tol.max_report; ++i) {
    std::string where = name + ":" + std::to_string(i + 1);
    if (i >= el.size()) {
      out.push_back(where + ": unexpected line " + short_dump(json::parse(al[i], nullptr, false)));
      continue;
    }
    if (i >= al.size()) {
      out.push_back(where + ": missing line (expected " + el[i].substr(0, 120) + ")");
      continue;
    }
    if (el[i] == al[i]) continue;
    json e = json::parse(el[i], nullptr, false), a = json::parse(al[i], nullptr, false);
    if (e.is_discarded() || a.is_discarded()) {
      out.push_back(where + ": expected \"" + el[i].substr(0, 120) + "\", got \"" + al[i].substr(0, 120) + "\"");
      continue;
    }
    std::vector<std::string> d;
    diff_json(e, a, "", tol.number, d);
    for (const auto& s : d) out.push_back(where + ": " + s);
  }
  if (el.size() != al.size())
    out.push_back(name + ": expected " + std::to_string(el.size()) + " lines, got " + std::to_string(al.size()));
  return out;
}

std::vector<std::string> compare_images(const fs::path& expected, const fs::path& actual, const std::string& name,
                                        const Tolerances& tol) {
  cv::Mat e = cv::imread(expected.string(), cv::IMREAD_UNCHANGED), a = cv::imread(actual.string(), cv::IMREAD_UNCHANGED);
  if (e.empty()) return {name + ": cannot read the expected image"};
  if (a.empty()) return {name + ": cannot read the output image"};
  if (e.size() != a.size() || e.type() != a.type()) {
    std::ostringstream o;
    o << name << ": expected " << e.cols << "x" << e.rows << " with " << e.channels() << " channels, got " << a.cols
      << "x" << a.rows << " with " << a.channels() << " channels";
    return {o.str()};
  }
  cv::Mat diff;
  cv::absdiff(e, a, diff);
  cv::Mat flat = diff.reshape(1, diff.rows);
  cv::Mat bad = flat > tol.pixel;
  int n = cv::countNonZero(bad);
  if (n == 0) return {};
  double maxv = 0;
  cv::Point where;
  cv::minMaxLoc(flat, nullptr, &maxv, nullptr, &where);
  std::ostringstream o;
  o << name << ": " << n << " pixel values differ by more than " << tol.pixel << " (largest " << maxv << " at x="
    << where.x / e.channels() << ", y=" << where.y << ")";
  return {o.str()};
}

std::vector<std::string> compare_trees(const fs::path& expected, const fs::path& actual, const Tolerances& tol) {
  std::vector<std::string> out;
  std::set<std::string> exp_files, act_files;
  if (fs::exists(expected))
    for (const auto& e : fs::recursive_directory_iterator(expected))
      if (e.is_regular_file()) exp_files.insert(fs::relative(e.path(), expected).generic_string());
  if (fs::exists(actual))
    for (const auto& e : fs::recursive_directory_iterator(actual))
      if (e.is_regular_file()) act_files.insert(fs::relative(e.path(), actual).generic_string());
  for (const auto& f : exp_files)
    if (!act_files.contains(f)) out.push_back(f + ": expected, but the graph did not write it");
  for (const auto& f : act_files)
    if (!exp_files.contains(f)) out.push_back(f + ": written, but not in expected/ (run with --update to accept)");
  for (const auto& f : exp_files) {
    if (!act_files.contains(f)) continue;
    fs::path e = expected / f, a = actual / f;
    std::vector<std::string> d;
    auto ext = e.extension().string();
    if (ext == ".jsonl" || ext == ".json") d = compare_jsonl(e, a, f, tol);
    else if (is_image(e)) d = compare_images(e, a, f, tol);
    else {
      std::ifstream ei(e, std::ios::binary), ai(a, std::ios::binary);
      std::string es((std::istreambuf_iterator<char>(ei)), {}), as((std::istreambuf_iterator<char>(ai)), {});
      if (es != as) d.push_back(f + ": contents differ (" + std::to_string(es.size()) + " vs " + std::to_string(as.size()) + " bytes)");
    }
    out.insert(out.end(), d.begin(), d.end());
  }
  return out;
}

}  // namespace fovea::cli
