// `fovea eval-track VIDEO_OR_PATTERN GT.txt`: person-tracking figures on a MOTChallenge sequence
// (protocol: ../shared/data/README.md; output: DESIGN §13; docs/person-following-eval.md).
// Every ground-truth track with at least --min-boxes boxes is tracked from its first box for up
// to --max-frames frames by OpenCV's CamShift, KCF and CSRT and by the project's tracker graph,
// which runs through the engine (deterministic, single-threaded) with `region` set to the first
// box and its camera source replaced by the frames in memory.
#include <opencv2/imgproc.hpp>
#include <opencv2/tracking.hpp>
#include <opencv2/video/tracking.hpp>
#include <opencv2/videoio.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>

#include "engine/runtime.hpp"
#include "tools/cli.hpp"
#include "tools/eval_track.hpp"

namespace fovea::cli {

namespace {

using Clock = std::chrono::steady_clock;

// --trace: one CSV line per scored frame (tracker, track, frame, box, ground truth).
std::ofstream trace;
void score_frame(TrackerScore& score, int track, int frame, const Box& box, const Box& truth) {
  score.add(box, truth);
  if (trace.is_open())
    trace << score.name << ',' << track << ',' << frame << ',' << box[0] << ',' << box[1] << ',' << box[2] << ','
          << box[3] << ',' << truth[0] << ',' << truth[1] << ',' << truth[2] << ',' << truth[3] << '\n';
}
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

cv::Rect to_rect(const Box& b, cv::Size frame) {
  return cv::Rect(static_cast<int>(std::lround(b[0])), static_cast<int>(std::lround(b[1])),
                  static_cast<int>(std::lround(b[2])), static_cast<int>(std::lround(b[3]))) &
         cv::Rect(0, 0, frame.width, frame.height);
}
Box to_box(const cv::Rect& r) { return {double(r.x), double(r.y), double(r.width), double(r.height)}; }

// ---- frames: decoded once, in order; tracks ask for ranges with non-decreasing starts ----

class FrameReader {
 public:
  explicit FrameReader(const std::string& uri) : uri_(uri) {
    if (!capture_.open(uri_)) throw std::runtime_error(uri_ + ": cannot open the video or image pattern");
  }
  // Frames first..last (1-based, inclusive, cut at the end of the video).
  std::vector<cv::Mat> range(int first, int last) {
    cache_.erase(cache_.begin(), cache_.lower_bound(first));
    cv::Mat f;
    while (next_ <= last && capture_.read(f)) {
      if (next_ >= first) cache_[next_] = f.clone();
      ++next_;
    }
    std::vector<cv::Mat> out;
    for (auto it = cache_.lower_bound(first); it != cache_.end() && it->first <= last; ++it) out.push_back(it->second);
    return out;
  }

 private:
  std::string uri_;
  cv::VideoCapture capture_;
  std::map<int, cv::Mat> cache_;
  int next_ = 1;
};

// ---- the engine side: an in-memory source and a sink that keeps the person's box per frame ----

struct Feed {
  std::vector<cv::Mat> frames;
  std::vector<std::optional<Box>> boxes;  // per frame: the first blob, or none
};

class FeedSource final : public Node {
 public:
  static constexpr Out<cv::Mat> kImage{0};
  explicit FeedSource(Feed& feed) : feed_(feed) {}
  static NodeSpec spec() {
    return SpecBuilder("eval.frames", "eval-track: the frames of one track, from memory")
        .source(SourceKind::file)
        .output(kImage, "image", "BGR8 frame");
  }
  void process(Context& ctx) override {
    if (next_ >= feed_.frames.size()) return ctx.end_of_stream();
    ctx.out(kImage, feed_.frames[next_++]);
  }

 private:
  Feed& feed_;
  size_t next_ = 0;
};

class FeedSink final : public Node {
 public:
  static constexpr In<Blobs> kBlobs{0};
  explicit FeedSink(Feed& feed) : feed_(feed) {}
  static NodeSpec spec() {
    return SpecBuilder("eval.capture", "eval-track: keeps the tracker's first blob per frame")
        .input(kBlobs, "blobs", InputMode::trigger, "the tracked person");
  }
  void process(Context& ctx) override {
    const Blobs* b = ctx.in(kBlobs);
    const auto seq = static_cast<size_t>(ctx.wave().seq);
    if (feed_.boxes.size() <= seq) feed_.boxes.resize(seq + 1);
    if (b && !b->empty()) {
      const auto& r = b->front().bbox;
      feed_.boxes[seq] = Box{double(r[0]), double(r[1]), double(r[2]), double(r[3])};
    }
  }

 private:
  Feed& feed_;
};

struct EvalArgs {
  std::string video, gt;
  std::string graph;  // empty: default_graph()
  std::string source = "camera", output = "tracker.blobs";
  GraphOptions graph_options;
  int min_boxes = 40, max_frames = 100, opencv_threads = 1;
  std::vector<std::string> trackers{"camshift", "kcf", "csrt", "own"};
  bool quiet = false;
  std::string trace;
};

// One track through the own graph; fills score. Returns false (after printing why) on a graph error.
bool run_own(const EvalArgs& a, Registry& registry, Feed& feed, const Box& start, const GtTrack& t,
             TrackerScore& score) {
  LoadOptions lo = a.graph_options.load_options();
  const cv::Rect r = to_rect(start, feed.frames.front().size());
  lo.args["region"] = json::array({r.x, r.y, r.width, r.height});
  const cv::Rect torso = to_rect(torso_of(start), feed.frames.front().size());
  lo.args["torso"] = json::array({torso.x, torso.y, torso.width, torso.height});
  lo.args["video"] = a.video;
  LoadResult res = load_graph_file(a.graph, lo);
  if (res.ok()) {
    auto it = res.graph.nodes.find(a.source);
    if (it == res.graph.nodes.end()) {
      std::cerr << a.graph << ": no source node \"" << a.source << "\" to feed (--source)\n";
      return false;
    }
    it->second.type = "eval.frames";
    it->second.params = json::object();
    it->second.param_origin.clear();
    const auto dot = a.output.find('.');
    if (dot == std::string::npos) {
      std::cerr << "--output must be NODE.PORT, got \"" << a.output << "\"\n";
      return false;
    }
    NodeDecl sink;
    sink.id = "eval_capture";
    sink.type = "eval.capture";
    sink.file = res.graph.file;
    res.graph.nodes[sink.id] = sink;
    res.graph.edges.push_back(
        {{a.output.substr(0, dot), a.output.substr(dot + 1)}, {sink.id, "blobs"}, res.graph.file, ""});
    res.errors = validate_graph(res.graph, registry);
  }
  if (!res.ok()) {
    print_diagnostics(res.errors);
    return false;
  }
  RunOptions opt;
  opt.deterministic = true;
  opt.threads = 1;
  feed.boxes.clear();
  std::unique_ptr<Runtime> rt = make_runtime(registry, std::move(res.graph), opt, a.graph);
  if (!rt) return false;
  int errors = 0;
  rt->bus().subscribe({"node.error"}, {}, [&](const Event& e) {
    if (++errors <= 3)
      std::cerr << "error: " << e.node << " wave " << e.seq << ": " << e.payload.value("message", "") << "\n";
  });
  // Time from the end of the startup wave to the end of the run: tracking only, like the baselines.
  Clock::time_point after_init{};
  rt->on_wave([&](const WaveMeta&) {
    if (after_init == Clock::time_point{}) after_init = Clock::now();
  });
  rt->run();
  score.seconds += seconds_since(after_init);
  std::optional<Box> last;
  const int first = t.first_frame();
  for (size_t i = 0; i < feed.frames.size(); ++i) {
    if (i < feed.boxes.size() && feed.boxes[i]) last = feed.boxes[i];
    if (i == 0) continue;
    auto gt = t.boxes.find(first + static_cast<int>(i));
    if (gt != t.boxes.end()) score_frame(score, t.id, gt->first, last.value_or(Box{}), gt->second);
  }
  return errors == 0;
}

// OpenCV's CamShift as in its sample: a hue histogram of the first box (pixels with enough
// saturation and value), back-projected each frame.
class CamShiftTracker {
 public:
  void init(const cv::Mat& frame, const cv::Rect& box) {
    window_ = box;
    cv::Mat hsv, mask;
    cv::cvtColor(frame, hsv, cv::COLOR_BGR2HSV);
    cv::inRange(hsv, cv::Scalar(0, 60, 32), cv::Scalar(180, 255, 255), mask);
    const int channels[] = {0}, bins[] = {16};
    const float range[] = {0, 180};
    const float* ranges[] = {range};
    cv::Mat roi = hsv(box), roi_mask = mask(box);
    cv::calcHist(&roi, 1, channels, roi_mask, hist_, 1, bins, ranges);
    cv::normalize(hist_, hist_, 0, 255, cv::NORM_MINMAX);
  }
  cv::Rect update(const cv::Mat& frame) {
    cv::Mat hsv, mask, back;
    cv::cvtColor(frame, hsv, cv::COLOR_BGR2HSV);
    cv::inRange(hsv, cv::Scalar(0, 60, 32), cv::Scalar(180, 255, 255), mask);
    const int channels[] = {0};
    const float range[] = {0, 180};
    const float* ranges[] = {range};
    cv::calcBackProject(&hsv, 1, channels, hist_, back, ranges);
    back &= mask;
    if (window_.area() <= 1) window_ = cv::Rect(0, 0, frame.cols, frame.rows);  // lost: search everywhere
    const cv::RotatedRect r =
        cv::CamShift(back, window_, cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 10, 1));
    return r.boundingRect() & cv::Rect(0, 0, frame.cols, frame.rows);
  }

 private:
  cv::Mat hist_;
  cv::Rect window_;
};

void run_baseline(const std::string& name, const std::vector<cv::Mat>& frames, const Box& start, const GtTrack& t,
                  TrackerScore& score) {
  const cv::Rect box0 = to_rect(start, frames.front().size());
  CamShiftTracker camshift;
  cv::Ptr<cv::Tracker> tracker;
  if (name == "camshift") camshift.init(frames.front(), box0);
  else {
    tracker = name == "kcf" ? cv::Ptr<cv::Tracker>(cv::TrackerKCF::create())
                            : cv::Ptr<cv::Tracker>(cv::TrackerCSRT::create());
    tracker->init(frames.front(), box0);
  }
  cv::Rect box = box0;
  for (size_t i = 1; i < frames.size(); ++i) {
    const auto t0 = Clock::now();
    if (tracker) {
      cv::Rect next;
      if (tracker->update(frames[i], next)) box = next;  // a failed update keeps the last box
    } else {
      box = camshift.update(frames[i]);
    }
    score.seconds += seconds_since(t0);
    auto gt = t.boxes.find(t.first_frame() + static_cast<int>(i));
    if (gt != t.boxes.end()) score_frame(score, t.id, gt->first, to_box(box), gt->second);
  }
}

// graphs/behaviours/track_person.json from the working directory, the install tree
// (bin/../share/fovea/graphs) or the source tree above a build folder (build/<preset>/fovea).
std::string default_graph() {
  namespace fs = std::filesystem;
  const fs::path rel = "graphs/behaviours/track_person.json";
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec).parent_path();
  for (const fs::path& p : {fs::current_path() / rel, exe / "../share/fovea" / rel, exe / "../.." / rel})
    if (fs::exists(p)) return p.lexically_normal().string();
  return rel.string();
}

int eval_track(EvalArgs a, const GlobalOptions& g) {
  if (a.graph.empty()) a.graph = default_graph();
  cv::setNumThreads(a.opencv_threads);
  std::map<int, GtTrack> gt;
  try {
    gt = read_mot_gt(a.gt);
  } catch (const std::exception& e) {
    std::cerr << "fovea eval-track: " << e.what() << "\n";
    return kUsage;
  }
  const auto tracks = eval_tracks(gt, static_cast<size_t>(a.min_boxes));
  if (!a.trace.empty()) {
    trace.open(a.trace);
    if (!trace) {
      std::cerr << "fovea eval-track: cannot write " << a.trace << "\n";
      return kUsage;
    }
    trace << "tracker,track,frame,x,y,w,h,gt_x,gt_y,gt_w,gt_h\n";
  }
  Registry registry = make_registry(g);
  Feed feed;
  registry.add(NodeSpec(FeedSource::spec()), [&feed] { return std::unique_ptr<Node>(new FeedSource(feed)); });
  registry.add(NodeSpec(FeedSink::spec()), [&feed] { return std::unique_ptr<Node>(new FeedSink(feed)); });

  std::vector<TrackerScore> scores;
  for (const auto& name : a.trackers) scores.push_back({name});
  std::unique_ptr<FrameReader> reader;
  try {
    reader = std::make_unique<FrameReader>(a.video);
  } catch (const std::exception& e) {
    std::cerr << "fovea eval-track: " << e.what() << "\n";
    return kUsage;
  }
  size_t n = 0;
  for (const GtTrack* t : tracks) {
    ++n;
    const int first = t->first_frame();
    feed.frames = reader->range(first, first + a.max_frames);
    if (feed.frames.size() < 2) continue;
    if (!a.quiet)
      std::cerr << "eval-track: track " << t->id << " (" << n << "/" << tracks.size() << "), frames " << first << ".."
                << first + static_cast<int>(feed.frames.size()) - 1 << "\n";
    const Box& start = t->boxes.begin()->second;
    for (auto& s : scores) {
      ++s.tracks;
      const int frames0 = s.frames, centre0 = s.centre;
      if (s.name == "own") {
        if (!run_own(a, registry, feed, start, *t, s)) return kRuntimeFailure;
      } else {
        run_baseline(s.name, feed.frames, start, *t, s);
      }
      if (!a.quiet && s.frames > frames0)
        std::cerr << "  " << s.name << ": centre " << s.centre - centre0 << "/" << s.frames - frames0 << "\n";
    }
  }
  for (const auto& s : scores) std::cout << s.line() << "\n";
  if (trace.is_open()) trace.close();
  return kOk;
}

}  // namespace

void add_eval_track(CLI::App& app, GlobalOptions& g) {
  auto a = std::make_shared<EvalArgs>();
  auto* cmd = app.add_subcommand(
      "eval-track",
      "person-tracking figures on a MOTChallenge sequence: OpenCV's CamShift, KCF and CSRT, then the tracker graph");
  cmd->add_option("video", a->video, "video file or image pattern (frames/f_%04d.png); frame 1 is its first frame")
      ->required();
  cmd->add_option("gt", a->gt, "MOTChallenge gt.txt: frame, id, left, top, width, height, conf, ...")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--graph", a->graph,
                  "tracker graph; its ${region} is set to each track's first box and ${torso} to that "
                  "box's shirt part (middle half of the width, 18-48 % of the height) "
                  "(default: graphs/behaviours/track_person.json)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--source", a->source, "node of the graph replaced by the frames in memory")->capture_default_str();
  cmd->add_option("--output", a->output, "NODE.PORT (blobs) whose first blob is the tracker's box")
      ->capture_default_str();
  a->graph_options.add_to(cmd);
  cmd->add_option("--min-boxes", a->min_boxes, "tracks with fewer ground-truth boxes are skipped")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--max-frames", a->max_frames, "frames tracked after the startup frame")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--trackers", a->trackers, "which to run, in this order: camshift, kcf, csrt, own")
      ->delimiter(',')
      ->check(CLI::IsMember({"camshift", "kcf", "csrt", "own"}));
  cmd->add_option("--opencv-threads", a->opencv_threads, "cv::setNumThreads for every tracker (1: single-threaded)")
      ->check(CLI::Range(0, 256))
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", a->quiet, "no progress lines on stderr");
  cmd->add_option("--trace", a->trace, "CSV file: every scored frame's box and ground-truth box per tracker and track");
  cmd->footer(
      "Output: one line per tracker, `<tracker>: tracks=N frames=N success=0.xxx centre=0.xxx "
      "ms_per_frame=x.xx` (DESIGN §13). success: IoU >= 0.5; centre: the box centre inside the "
      "ground-truth box. ms_per_frame counts tracking only (not decoding, not the startup frame).");
  cmd->callback([a, &g] { throw ExitWith{eval_track(*a, g)}; });
}

}  // namespace fovea::cli
