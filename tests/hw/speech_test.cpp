// hw.speech and speech.script: WAV files written through espeak-ng and read back byte by byte
// (RIFF header, duration, not silence), one file and one speech.said per sentence in order,
// clear configuration errors, the loudspeaker (played where a sound device exists, reported once
// and kept running where none does), speech.heard from the input and from the parameter, and the
// script source on the virtual clock.
#include <gtest/gtest.h>

#include <cmath>
#include <condition_variable>
#include <cstring>
#include <fstream>
#include <mutex>

#include "engine/graph.hpp"
#include "engine/runtime.hpp"
#include "hw/speech/audio_out.hpp"
#include "hw/speech/loudspeaker.hpp"
#include "hw/speech/speech_node.hpp"
#include "hw/speech/speech_script.hpp"
#include "hw/speech/speech_sentence.hpp"
#include "tests/cli/temp_dir.hpp"
#include "tests/support/harness.hpp"

namespace fovea::testing {
namespace {

namespace fs = std::filesystem;
using hw::Speech;
using hw::SpeechScript;

const Registry& speech_registry() {
  static const Registry registry = [] {
    Registry r;
    r.add<Speech>();
    r.add<SpeechScript>();
    r.add<hw::SpeechSentence>();
    return r;
  }();
  return registry;
}

// A WAV file as its bytes say, parsed here from the format's definition, not by the code under test.
struct WavFile {
  std::string riff, wave, fmt, data;
  uint32_t riff_size = 0, fmt_size = 0, data_size = 0, sample_rate = 0, byte_rate = 0;
  uint16_t format = 0, channels = 0, block_align = 0, bits = 0;
  size_t file_size = 0;
  std::vector<int16_t> samples;
  double duration() const { return sample_rate ? static_cast<double>(samples.size()) / sample_rate : 0; }
};

uint32_t le(const std::string& b, size_t at, int bytes) {
  uint32_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(b[at + static_cast<size_t>(i)]);
  return v;
}

WavFile read_wav(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  WavFile w;
  w.file_size = b.size();
  if (b.size() < 44) return w;
  w.riff = b.substr(0, 4), w.riff_size = le(b, 4, 4), w.wave = b.substr(8, 4);
  w.fmt = b.substr(12, 4), w.fmt_size = le(b, 16, 4);
  w.format = static_cast<uint16_t>(le(b, 20, 2)), w.channels = static_cast<uint16_t>(le(b, 22, 2));
  w.sample_rate = le(b, 24, 4), w.byte_rate = le(b, 28, 4);
  w.block_align = static_cast<uint16_t>(le(b, 32, 2)), w.bits = static_cast<uint16_t>(le(b, 34, 2));
  w.data = b.substr(36, 4), w.data_size = le(b, 40, 4);
  for (size_t at = 44; at + 1 < b.size(); at += 2) w.samples.push_back(static_cast<int16_t>(le(b, at, 2)));
  return w;
}

double rms(const std::vector<int16_t>& s) {
  double sum = 0;
  for (int16_t v : s) sum += static_cast<double>(v) * v;
  return s.empty() ? 0 : std::sqrt(sum / static_cast<double>(s.size()));
}

json wav_params(const fs::path& dir, json extra = json::object()) {
  json p = {{"output", "wav"}, {"path", (dir / "said" / "speech_%03d.wav").string()}};
  p.update(extra);
  return p;
}

// Events the node publishes on the bus from its own thread or from update(), waited for with a
// condition variable.
class BusLog {
 public:
  explicit BusLog(EventBus& bus) : bus_(bus) {
    id_ = bus.subscribe({"speech.*"}, {}, [this](const Event& e) {
      std::lock_guard lock(mu_);
      events_.push_back(e);
      cv_.notify_all();
    });
  }
  ~BusLog() { bus_.unsubscribe(id_); }
  // The events so far once there are at least n (or after a minute: a test failure, not a wait).
  std::vector<Event> wait_for(size_t n) {
    std::unique_lock lock(mu_);
    cv_.wait_for(lock, std::chrono::seconds(60), [&] { return events_.size() >= n; });
    return events_;
  }
  std::vector<Event> now() {
    std::lock_guard lock(mu_);
    return events_;
  }

 private:
  EventBus& bus_;
  int id_ = 0;
  std::mutex mu_;
  std::condition_variable cv_;
  std::vector<Event> events_;
};

void expect_config_error(const json& params, const std::string& says) {
  try {
    NodeHarness h(speech_registry(), "hw.speech", params);
    ADD_FAILURE() << "configure accepted " << params.dump();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
  }
}

TEST(Speech, WritesAWavFileThroughEspeak) {
  test::TempDir dir("fovea-speech");
  NodeHarness h(speech_registry(), "hw.speech", wav_params(dir.path()));
  const std::string sentence = "Bring the red ball from the kitchen to the hall.";  // 10 words
  h.push("text", Text{sentence});
  ASSERT_TRUE(h.step()) << h.error();
  ASSERT_EQ(h.events().size(), 1u);
  const Event& said = h.events()[0];
  EXPECT_EQ(said.name, "speech.said");
  EXPECT_EQ(said.payload["text"], sentence);
  EXPECT_EQ(said.payload["output"], "wav");
  const fs::path file = dir.path() / "said" / "speech_000.wav";
  EXPECT_EQ(said.payload["file"], file.string());
  ASSERT_TRUE(fs::exists(file));
  EXPECT_FALSE(fs::exists(file.string() + ".part"));

  WavFile w = read_wav(file);
  EXPECT_EQ(w.riff, "RIFF");
  EXPECT_EQ(w.riff_size, w.file_size - 8);
  EXPECT_EQ(w.wave, "WAVE");
  EXPECT_EQ(w.fmt, "fmt ");
  EXPECT_EQ(w.fmt_size, 16u);
  EXPECT_EQ(w.format, 1);  // PCM
  EXPECT_EQ(w.channels, 1);
  EXPECT_EQ(w.sample_rate, static_cast<uint32_t>(hw::speech::Voice::instance().sample_rate()));
  EXPECT_EQ(w.sample_rate, 22050u);  // espeak-ng's own voices
  EXPECT_EQ(w.bits, 16);
  EXPECT_EQ(w.block_align, 2);
  EXPECT_EQ(w.byte_rate, w.sample_rate * 2);
  EXPECT_EQ(w.data, "data");
  EXPECT_EQ(w.data_size, w.file_size - 44);
  EXPECT_EQ(w.samples.size() * 2, w.data_size);
  EXPECT_NEAR(said.payload["duration"].get<double>(), w.duration(), 1e-9);
  // 10 words at 175 words per minute: about 3.4 s of speech; espeak-ng adds pauses of its own.
  EXPECT_GT(w.duration(), 1.7);
  EXPECT_LT(w.duration(), 6.9);
  EXPECT_GT(rms(w.samples), 300.0) << "the file holds silence";
  int peak = 0;
  for (int16_t s : w.samples) peak = std::max(peak, std::abs(static_cast<int>(s)));
  EXPECT_GT(peak, 4000);
}

TEST(Speech, RateChangesTheDuration) {
  test::TempDir dir("fovea-speech");
  const std::string sentence = "Searching for the blue cylinder in stock one.";
  NodeHarness slow(speech_registry(), "hw.speech", {{"output", "none"}, {"rate", 120}});
  NodeHarness fast(speech_registry(), "hw.speech", {{"output", "none"}, {"rate", 360}});
  slow.push("text", Text{sentence});
  fast.push("text", Text{sentence});
  ASSERT_TRUE(slow.step()) << slow.error();
  ASSERT_TRUE(fast.step()) << fast.error();
  ASSERT_EQ(slow.events().size(), 1u);
  ASSERT_EQ(fast.events().size(), 1u);
  EXPECT_EQ(slow.events()[0].payload["output"], "none");
  EXPECT_FALSE(slow.events()[0].payload.contains("file"));
  double d_slow = slow.events()[0].payload["duration"], d_fast = fast.events()[0].payload["duration"];
  EXPECT_LT(d_fast, 0.6 * d_slow) << "360 words per minute must be much shorter than 120";
  // A dynamic parameter: the same node speaks faster after the update.
  slow.set_param("rate", 360);
  slow.push("text", Text{sentence});
  ASSERT_TRUE(slow.step()) << slow.error();
  EXPECT_LT(slow.events()[0].payload["duration"].get<double>(), 0.6 * d_slow);
}

TEST(Speech, TwoSentencesTwoFilesTwoEventsInOrder) {
  test::TempDir dir("fovea-speech");
  NodeHarness h(speech_registry(), "hw.speech", wav_params(dir.path(), {{"voice", "en-us"}}));
  const std::vector<std::string> sentences = {"Hello.",
                                              "I found three blue cylinders in stock one and will bring them."};
  for (const auto& s : sentences) {
    h.push("text", Text{s});
    ASSERT_TRUE(h.step()) << h.error();
  }
  h.push("text", Text{"  \t "});  // blank: nothing to say
  ASSERT_TRUE(h.step()) << h.error();
  ASSERT_EQ(h.all_events().size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    const Event& e = h.all_events()[i];
    EXPECT_EQ(e.name, "speech.said");
    EXPECT_EQ(e.seq, static_cast<int64_t>(i));
    EXPECT_EQ(e.payload["text"], sentences[i]);
    char name[32];
    std::snprintf(name, sizeof name, "speech_%03zu.wav", i);
    EXPECT_EQ(e.payload["file"], (dir.path() / "said" / name).string());
    EXPECT_GT(rms(read_wav(dir.path() / "said" / name).samples), 300.0);
  }
  EXPECT_FALSE(fs::exists(dir.path() / "said" / "speech_002.wav"));
  double short_one = h.all_events()[0].payload["duration"], long_one = h.all_events()[1].payload["duration"];
  EXPECT_GT(long_one, 3 * short_one);
  EXPECT_NEAR(read_wav(dir.path() / "said" / "speech_001.wav").duration(), long_one, 1e-9);
}

TEST(Speech, BadSettingsAreConfigurationErrors) {
  test::TempDir dir("fovea-speech");
  expect_config_error({{"output", "none"}, {"voice", "klingon-xx"}}, "espeak-ng has no voice \"klingon-xx\"");
  expect_config_error({{"output", "none"}, {"data", (dir.path() / "nowhere").string()}}, "no espeak-ng data in");
  expect_config_error({{"output", "wav"}}, "output wav needs a path pattern");
  expect_config_error({{"output", "wav"}, {"path", (dir.path() / "s_%s.wav").string()}}, "only %d, %Nd, %0Nd");
  expect_config_error({{"output", "wav"}, {"path", (dir.path() / "s_%d.mp3").string()}}, "must end in .wav");
  // The parameter ranges are checked before configure, with the parameter's name.
  EXPECT_THROW(NodeHarness(speech_registry(), "hw.speech", {{"rate", 20}}), std::invalid_argument);

  // A bad voice in an update fails it and keeps the voice the node had.
  NodeHarness h(speech_registry(), "hw.speech", {{"output", "none"}});
  EXPECT_THROW(h.set_param("voice", "klingon-xx"), ConfigError);
  h.push("text", Text{"Still speaking."});
  ASSERT_TRUE(h.step()) << h.error();
  ASSERT_EQ(h.events().size(), 1u);
  EXPECT_GT(h.events()[0].payload["duration"].get<double>(), 0.3);
}

TEST(Speech, TheDataFolderIsOnePerProcess) {
  // The installed data (what espeak-ng found on its own) is accepted by name; another folder that
  // holds data is refused, because espeak-ng cannot hold two.
  const fs::path loaded = hw::speech::Voice::instance().data_dir();
  NodeHarness same(speech_registry(), "hw.speech", {{"output", "none"}, {"data", loaded.string()}});
  test::TempDir other("fovea-speech-data");
  std::ofstream(other.path() / "phontab") << "not really";
  expect_config_error({{"output", "none"}, {"data", other.path().string()}}, "holds one data folder at a time");
}

TEST(Speech, FileNamesNumberTheUtterances) {
  EXPECT_EQ(Speech::utterance_file("out/speech_%03d.wav", 7), "out/speech_007.wav");
  EXPECT_EQ(Speech::utterance_file("s%d.wav", 123), "s123.wav");
  EXPECT_EQ(Speech::utterance_file("s%4d.wav", 12), "s  12.wav");
  EXPECT_EQ(Speech::utterance_file("100%%/s_%02d.wav", 12345), "100%/s_12345.wav");
  EXPECT_EQ(Speech::utterance_file("always.wav", 3), "always.wav");
  EXPECT_THROW(Speech::utterance_file("s%x.wav", 1), std::invalid_argument);
  EXPECT_THROW(Speech::utterance_file("s%", 1), std::invalid_argument);
}

TEST(Speech, PlaysOnTheSoundDevice) {
  const std::string why = hw::speech::AudioOut::probe();
  if (!why.empty()) GTEST_SKIP() << "no sound device on this machine, playback not tested (" << why << ")";
  NodeHarness h(speech_registry(), "hw.speech", {{"output", "audio"}});
  BusLog log(h.bus());
  h.push("text", Text{"Hello."});
  ASSERT_TRUE(h.step()) << h.error();
  EXPECT_TRUE(h.events().empty()) << "played on the node's thread, reported on the bus";
  auto events = log.wait_for(1);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].name, "speech.said");
  EXPECT_EQ(events[0].payload["played"], true);
  EXPECT_EQ(events[0].node, "node");
}

TEST(Speech, WithoutASoundDeviceReportsOnceAndKeepsRunning) {
  const std::string why = hw::speech::AudioOut::probe();
  if (why.empty()) GTEST_SKIP() << "this machine has a sound device; the no-device path is tested where none exists";
  NodeHarness h(speech_registry(), "hw.speech", {{"output", "audio"}});
  BusLog log(h.bus());
  h.push("text", Text{"Hello."});
  ASSERT_TRUE(h.step()) << h.error();
  h.push("text", Text{"Is anybody there?"});
  ASSERT_TRUE(h.step()) << h.error();
  auto events = log.wait_for(3);
  ASSERT_EQ(events.size(), 3u);
  EXPECT_EQ(events[0].name, "speech.audio_unavailable");
  EXPECT_NE(events[0].payload["message"].get<std::string>().find("no audio device"), std::string::npos)
      << events[0].payload.dump();
  for (size_t i = 1; i < 3; ++i) {
    EXPECT_EQ(events[i].name, "speech.said");
    EXPECT_EQ(events[i].seq, static_cast<int64_t>(i - 1));
    EXPECT_EQ(events[i].payload["played"], false);
    EXPECT_EQ(events[i].payload["reason"], "no audio device");
    EXPECT_GT(events[i].payload["duration"].get<double>(), 0.3);
  }
  EXPECT_EQ(events[1].payload["text"], "Hello.");
  EXPECT_EQ(events[2].payload["text"], "Is anybody there?");
}

// A sound output that records what it is given. Its first write can be held until the test lets
// it go, so the queue behind a sentence that is playing can be filled without a sleep; its first
// `fail_opens` opens fail, as a missing device does.
class RecordingSink final : public hw::speech::SoundSink {
 public:
  explicit RecordingSink(int fail_opens = 0, bool hold_first_write = false)
      : fail_opens_(fail_opens), hold_(hold_first_write) {}
  std::string open(int rate) override {
    std::lock_guard lock(mu_);
    ++opens;
    if (fail_opens_ > 0) {
      --fail_opens_;
      return "no audio device: test";
    }
    rate_ = rate;
    open_ = true;
    return {};
  }
  bool is_open() const override { return open_; }
  std::string write(std::span<const int16_t> s) override {
    std::unique_lock lock(mu_);
    samples.insert(samples.end(), s.begin(), s.end());
    if (++writes == 1 && hold_) {
      playing_ = true;
      cv_.notify_all();
      cv_.wait(lock, [&] { return released_; });
    }
    return {};
  }
  void drain() override { ++drains; }
  void flush() override { ++flushes; }
  void close() override { open_ = false; }

  void wait_until_playing() {
    std::unique_lock lock(mu_);
    cv_.wait(lock, [&] { return playing_; });
  }
  void release() {
    std::lock_guard lock(mu_);
    released_ = true;
    cv_.notify_all();
  }
  // Read by the test after the loudspeaker's thread has been joined.
  std::vector<int16_t> samples;
  int opens = 0, writes = 0, drains = 0, flushes = 0;

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  int fail_opens_;
  bool hold_;
  bool open_ = false, playing_ = false, released_ = false;
  int rate_ = 0;
};

struct Report {
  std::string text;
  bool played;
  std::string reason;
};

// What a loudspeaker reported, from whichever thread, waited for with a condition variable.
class Reports {
 public:
  hw::speech::Loudspeaker::Done done() {
    return [this](const hw::speech::Utterance& u, bool played, const std::string& reason) {
      std::lock_guard lock(mu_);
      all_.push_back({u.text, played, reason});
      cv_.notify_all();
    };
  }
  hw::speech::Loudspeaker::Unavailable outage() {
    return [this](const std::string& why) {
      std::lock_guard lock(mu_);
      outages_.push_back(why);
    };
  }
  std::vector<Report> wait_for(size_t n) {
    std::unique_lock lock(mu_);
    cv_.wait_for(lock, std::chrono::seconds(60), [&] { return all_.size() >= n; });
    return all_;
  }
  std::vector<std::string> outages() {
    std::lock_guard lock(mu_);
    return outages_;
  }

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  std::vector<Report> all_;
  std::vector<std::string> outages_;
};

// A second of rising samples at 1 kHz: ten chunks of 0.1 s.
hw::speech::Utterance utterance(const std::string& text, int64_t seq) {
  hw::speech::Utterance u;
  u.text = text;
  u.seq = seq;
  u.pcm.sample_rate = 1000;
  for (int i = 0; i < 1000; ++i) u.pcm.samples.push_back(static_cast<int16_t>(i));
  return u;
}

TEST(Loudspeaker, PlaysEverySampleInOrderAndReportsEachUtterance) {
  Reports reports;
  auto sink = std::make_unique<RecordingSink>();
  RecordingSink* out = sink.get();
  hw::speech::Loudspeaker ls(1000, 8, reports.done(), reports.outage(), std::move(sink));
  ls.say(utterance("one", 0));
  ls.say(utterance("two", 1));
  auto r = reports.wait_for(2);
  ls.stop();
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].text, "one");
  EXPECT_EQ(r[1].text, "two");
  EXPECT_TRUE(r[0].played && r[1].played);
  EXPECT_TRUE(reports.outages().empty());
  EXPECT_EQ(out->opens, 1);
  EXPECT_EQ(out->writes, 20);  // 0.1 s chunks
  EXPECT_EQ(out->drains, 2);   // each one heard to the end before it is reported
  ASSERT_EQ(out->samples.size(), 2000u);
  for (size_t i = 0; i < 2000; ++i) ASSERT_EQ(out->samples[i], static_cast<int16_t>(i % 1000)) << i;
}

TEST(Loudspeaker, DropsTheOldestWaitingAndReportsWhatStopCut) {
  Reports reports;
  auto sink = std::make_unique<RecordingSink>(0, true);
  RecordingSink* out = sink.get();
  hw::speech::Loudspeaker ls(1000, 2, reports.done(), reports.outage(), std::move(sink));
  ls.say(utterance("playing", 0));
  out->wait_until_playing();
  for (int i = 1; i <= 3; ++i) ls.say(utterance("waiting " + std::to_string(i), i));
  auto dropped = reports.wait_for(1);  // reported by say() itself
  ASSERT_EQ(dropped.size(), 1u);
  EXPECT_EQ(dropped[0].text, "waiting 1");
  EXPECT_FALSE(dropped[0].played);
  EXPECT_EQ(dropped[0].reason, "dropped: more than 2 utterances waiting");
  ls.request_stop();
  out->release();
  ls.stop();
  auto r = reports.wait_for(4);
  ASSERT_EQ(r.size(), 4u);
  EXPECT_EQ(r[1].text, "playing");
  EXPECT_FALSE(r[1].played);
  EXPECT_EQ(r[1].reason, "interrupted");
  EXPECT_EQ(out->flushes, 1);
  EXPECT_EQ(out->samples.size(), 100u) << "one chunk went out before the stop";
  for (size_t i = 2; i < 4; ++i) {
    EXPECT_EQ(r[i].text, "waiting " + std::to_string(i));
    EXPECT_FALSE(r[i].played);
    EXPECT_EQ(r[i].reason, "stopped before it was played");
  }
}

TEST(Loudspeaker, ReportsAnOutageOnceAndUsesTheDeviceWhenItAppears) {
  Reports reports;
  auto sink = std::make_unique<RecordingSink>(2);  // the device appears at the third sentence
  RecordingSink* out = sink.get();
  hw::speech::Loudspeaker ls(1000, 8, reports.done(), reports.outage(), std::move(sink));
  for (int i = 0; i < 3; ++i) ls.say(utterance("s" + std::to_string(i), i));
  auto r = reports.wait_for(3);
  ls.stop();
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(reports.outages(), std::vector<std::string>{"no audio device: test"});
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_FALSE(r[i].played);
    EXPECT_EQ(r[i].reason, "no audio device");
  }
  EXPECT_TRUE(r[2].played) << r[2].reason;
  EXPECT_EQ(out->opens, 3);
  EXPECT_EQ(out->samples.size(), 1000u);
}

TEST(Speech, HeardInputGivesOneEventPerPacket) {
  NodeHarness h(speech_registry(), "hw.speech", {{"output", "none"}});
  const std::vector<std::string> heard = {"bring the red ball", "stop", "go to the kitchen"};
  for (const auto& s : heard) {
    h.push("heard", Text{s});
    ASSERT_TRUE(h.step()) << h.error();
  }
  h.push("heard", Text{""});
  ASSERT_TRUE(h.step()) << h.error();
  ASSERT_EQ(h.all_events().size(), heard.size());
  for (size_t i = 0; i < heard.size(); ++i) {
    EXPECT_EQ(h.all_events()[i].name, "speech.heard");
    EXPECT_EQ(h.all_events()[i].payload["text"], heard[i]);
    EXPECT_EQ(h.all_events()[i].payload["from"], "input");
  }
}

TEST(Speech, HeardParameterIsTheControlRequestStandIn) {
  NodeHarness h(speech_registry(), "hw.speech", {{"output", "none"}, {"heard", "said before the start"}});
  BusLog log(h.bus());
  h.set_param("heard", "bring the red ball");
  h.set_param("heard", "bring the red ball");  // no change: nothing new was heard
  h.set_param("heard", "");
  h.set_param("heard", "bring the red ball");
  h.set_param("rate", 200);  // another parameter: no event
  auto events = log.now();
  ASSERT_EQ(events.size(), 2u);
  for (const auto& e : events) {
    EXPECT_EQ(e.name, "speech.heard");
    EXPECT_EQ(e.node, "node");
    EXPECT_EQ(e.payload["text"], "bring the red ball");
    EXPECT_EQ(e.payload["from"], "control");
  }
}

TEST(SpeechScript, ParsesLinesAndNamesTheBadOne) {
  auto lines = SpeechScript::parse("# orders\n0\tbring the red ball\n\n1.5   stop here \r\n1.5\tgo\n", "s.txt");
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_DOUBLE_EQ(lines[0].at, 0);
  EXPECT_EQ(lines[0].text, "bring the red ball");
  EXPECT_DOUBLE_EQ(lines[1].at, 1.5);
  EXPECT_EQ(lines[1].text, "stop here");
  auto error_of = [](const std::string& text) {
    try {
      SpeechScript::parse(text, "s.txt");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error_of("0\tok\nsoon\tbring it\n"), "s.txt:2: expected \"seconds<TAB>sentence\", got \"soon\tbring it\"");
  EXPECT_EQ(error_of("2\tok\n1\tlate\n"), "s.txt:2: the time 1 s is earlier than the line before it");
  EXPECT_EQ(error_of("-1\tno\n"), "s.txt:1: the time must be 0 s or later");
  EXPECT_EQ(error_of("3\t  \n"), "s.txt:1: no sentence after the time");
  EXPECT_EQ(error_of("3x\tno\n"), "s.txt:1: expected \"seconds<TAB>sentence\", got \"3x\tno\"");
  EXPECT_THROW(NodeHarness(speech_registry(), "speech.script", {{"path", "/no/such/script.txt"}}), ConfigError);
}

TEST(SpeechScript, SaysAndHearsOnTheVirtualClock) {
  test::TempDir dir("fovea-speech");
  std::ofstream(dir.path() / "script.txt") << "0.5\tbring the red ball\n1.25\tstop\n1.25\tturn around\n";
  const std::string graph = R"({"fovea": 1, "nodes": {
      "person": {"type": "speech.script", "params": {"path": "script.txt", "tick": 0.05}},
      "speech": {"type": "hw.speech", "params": {"output": "wav", "path": "said/speech_%d.wav"}}},
    "edges": [["person.text", "speech.heard"], ["person.text", "speech.text"]]})";
  LoadResult r = load_graph_text(graph, "speech.json", dir.path());
  if (r.ok()) r.errors = validate_graph(r.graph, speech_registry());
  for (const auto& e : r.errors) ADD_FAILURE() << format(e);
  ASSERT_TRUE(r.errors.empty());
  RunOptions opt;
  opt.deterministic = true;
  Runtime rt(speech_registry(), r.graph, opt);
  std::vector<Event> events;
  rt.bus().subscribe({"speech.*"}, {}, [&](const Event& e) { events.push_back(e); });
  rt.run();
  // The third line is due with the second: it comes out one tick later.
  const std::vector<std::pair<double, std::string>> want = {
      {0.5, "bring the red ball"}, {1.25, "stop"}, {1.3, "turn around"}};
  ASSERT_EQ(events.size(), 2 * want.size());
  for (size_t i = 0; i < want.size(); ++i) {
    const Event& heard = events[2 * i];
    const Event& said = events[2 * i + 1];
    EXPECT_EQ(heard.name, "speech.heard");
    EXPECT_EQ(heard.payload["text"], want[i].second);
    EXPECT_NEAR(heard.stamp, want[i].first, 1e-6);
    EXPECT_EQ(said.name, "speech.said");
    EXPECT_EQ(said.payload["text"], want[i].second);
    EXPECT_EQ(said.stamp, heard.stamp);
    EXPECT_EQ(said.node, "speech");
    EXPECT_TRUE(fs::exists(dir.path() / "said" / ("speech_" + std::to_string(i) + ".wav")));
  }
}

// speech.sentence (the say skill's behaviour): its sentence once, then the end of its stream.
TEST(SpeechSentence, SaysItsSentenceOnceThenEnds) {
  NodeHarness say(speech_registry(), "speech.sentence", {{"text", "Cleaning up."}});
  ASSERT_TRUE(say.step()) << say.error();
  const Text* t = say.out<Text>("text");
  ASSERT_TRUE(t);
  EXPECT_EQ(t->text, "Cleaning up.");
  EXPECT_TRUE(say.step());
  EXPECT_TRUE(say.eos());
}

TEST(SpeechSentence, BlankTextIsAConfigError) {
  EXPECT_THROW(NodeHarness(speech_registry(), "speech.sentence", {{"text", " \t"}}), ConfigError);
  EXPECT_THROW(NodeHarness(speech_registry(), "speech.sentence", json::object()), std::invalid_argument);  // missing
}

}  // namespace
}  // namespace fovea::testing
