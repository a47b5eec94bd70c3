// `fovea ctl`: the client of `fovea serve` (docs/control-protocol.md).
//   fovea ctl [--socket PATH | --tcp HOST:PORT --token-file F] OP [WORDS...]   one request
//   fovea ctl ... -                                                           JSON lines from stdin
//   fovea ctl ... watch [PATTERN...] [--node ID]... [--count N]               print events
// Exit codes: 0 ok; 1 the server could not be reached or failed (`internal`); 2 a usage error or
// a request the server refused.
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <iostream>

#include "engine/control_client.hpp"
#include "engine/control_protocol.hpp"
#include "tools/cli.hpp"

namespace fovea::cli {

namespace {

struct CtlArgs {
  std::string socket;
  std::string tcp;
  std::string token_file;
  std::string json_args;
  bool dry_run = false;
  bool raw = false;
  double timeout = 60;
};

volatile std::sig_atomic_t g_interrupted = 0;
void on_interrupt(int) { g_interrupted = 1; }

[[noreturn]] void usage(const std::string& message) {
  std::cerr << "fovea ctl: " << message << "\n";
  throw ExitWith{kUsage};
}

int timeout_ms(const CtlArgs& a) { return a.timeout <= 0 ? -1 : static_cast<int>(a.timeout * 1000); }

control::ControlClient connect(const CtlArgs& a) {
  try {
    if (!a.tcp.empty()) {
      if (a.token_file.empty()) usage("--tcp needs --token-file: the server asks for the token on hello");
      std::ifstream in(a.token_file);
      if (!in) usage("cannot read the token file " + a.token_file);
      std::string token((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      while (!token.empty() && std::isspace(static_cast<unsigned char>(token.back()))) token.pop_back();
      auto c = control::ControlClient::connect_tcp(a.tcp);
      json r = c.request("hello", {{"token", token}, {"client", "fovea ctl"}}, timeout_ms(a));
      if (!r.value("ok", false)) {
        std::cerr << "fovea ctl: " << r["error"].value("message", "hello refused") << "\n";
        throw ExitWith{kUsage};
      }
      return c;
    }
    std::string path = a.socket;
    if (path.empty())
      if (const char* env = std::getenv("FOVEA_SOCKET")) path = env;
    if (path.empty()) usage("no socket: pass --socket PATH (fovea serve prints it) or set FOVEA_SOCKET");
    return control::ControlClient::connect_unix(path);
  } catch (const std::runtime_error& e) {
    std::cerr << "fovea ctl: " << e.what() << "\n";
    throw ExitWith{kRuntimeFailure};
  }
}

// An error reply: 1 when the server failed, 2 when it refused the request.
int exit_code_of(const json& reply) {
  if (reply.value("ok", false)) return kOk;
  std::string code = reply.contains("error") ? reply["error"].value("code", "internal") : "internal";
  return code == "internal" ? kRuntimeFailure : kUsage;
}

void print_error(const json& reply) {
  const json& e = reply["error"];
  std::cerr << "fovea ctl: " << e.value("code", "?") << ": " << e.value("message", "");
  if (e.contains("path")) std::cerr << " (at " << e["path"].get<std::string>() << ")";
  std::cerr << "\n";
  if (e.contains("errors") && e["errors"].size() > 1)
    for (const auto& d : e["errors"])
      std::cerr << "  " << d.value("pointer", "") << ": " << d.value("message", "") << "\n";
}

// Options written after OP: `fovea ctl tx '[...]' --dry-run`, `fovea ctl watch 'object.*' --node seg`.
struct Words {
  std::vector<std::string> positional, nodes;
  bool dry_run = false;
  std::string json_args;
  int64_t count = 0;
};

Words split_words(const std::vector<std::string>& words) {
  Words w;
  for (size_t i = 0; i < words.size(); ++i) {
    const std::string& s = words[i];
    auto next = [&]() -> const std::string& {
      if (i + 1 >= words.size()) usage(s + " needs a value");
      return words[++i];
    };
    if (s == "--dry-run") w.dry_run = true;
    else if (s == "--json") w.json_args = next();
    else if (s == "--node") w.nodes.push_back(next());
    else if (s == "--count") {
      try {
        w.count = std::stoll(next());
      } catch (const std::exception&) {
        usage("--count needs a number");
      }
    } else w.positional.push_back(s);
  }
  return w;
}

int one_shot(const CtlArgs& a, const std::string& op, const std::vector<std::string>& rest) {
  Words w = split_words(rest);
  json args = json::object();
  bool has_json = !a.json_args.empty() || !w.json_args.empty();
  try {
    if (!w.positional.empty() || !has_json) args = control::args_from_words(op, w.positional);
  } catch (const std::invalid_argument& e) {
    usage(e.what());
  }
  for (const std::string& text : {a.json_args, w.json_args}) {
    if (text.empty()) continue;
    json extra = json::parse(text, nullptr, false);
    if (!extra.is_object()) usage("--json needs a JSON object of args, e.g. '{\"node\": \"seg\"}'");
    args.update(extra);
  }
  if (a.dry_run || w.dry_run) args["dry_run"] = true;
  control::ControlClient c = connect(a);
  json reply;
  try {
    reply = c.request(op, args, timeout_ms(a));
  } catch (const std::runtime_error& e) {
    std::cerr << "fovea ctl: " << e.what() << "\n";
    return kRuntimeFailure;
  }
  if (a.raw) std::cout << control::encode_line(reply);
  else if (reply.value("ok", false))
    std::cout << reply["result"].dump(2, ' ', false, json::error_handler_t::replace) << "\n";
  if (!reply.value("ok", false) && !a.raw) print_error(reply);
  return exit_code_of(reply);
}

bool blank(const std::string& s) { return s.find_first_not_of(" \t\r") == std::string::npos; }

// Script mode: each non-blank stdin line is sent as it is; every line the server sends back
// (replies and any events in between) is printed as it arrives.
int script(const CtlArgs& a) {
  control::ControlClient c = connect(a);
  int code = kOk;
  std::string line;
  while (std::getline(std::cin, line)) {
    if (blank(line)) continue;
    try {
      c.send_line(line);
      for (;;) {
        auto got = c.read_line(timeout_ms(a));
        if (!got) throw std::runtime_error(c.eof() ? "the server closed the connection" : "no reply in time");
        std::cout << *got << "\n" << std::flush;
        json m = json::parse(*got, nullptr, false);
        if (m.is_object() && m.contains("event")) continue;
        if (int e = exit_code_of(m); e != kOk && code != kRuntimeFailure) code = e;
        break;
      }
    } catch (const std::runtime_error& e) {
      std::cerr << "fovea ctl: " << e.what() << "\n";
      return kRuntimeFailure;
    }
  }
  return code;
}

int watch(const CtlArgs& a, const std::vector<std::string>& rest) {
  Words w = split_words(rest);
  control::ControlClient c = connect(a);
  json args = {{"patterns", w.positional}, {"nodes", w.nodes}};
  struct sigaction sa {};
  sa.sa_handler = on_interrupt;  // no SA_RESTART: poll returns, the loop sees the flag
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  try {
    json r = c.request("events.subscribe", args, timeout_ms(a));
    if (!r.value("ok", false)) {
      print_error(r);
      return exit_code_of(r);
    }
    std::cerr << "fovea ctl: watching (subscription " << r["result"]["subscription"] << "); Ctrl-C ends\n";
    int64_t seen = 0;
    while (!g_interrupted) {
      auto line = c.read_line(-1);
      if (!line) {
        if (c.eof()) {
          std::cerr << "fovea ctl: the server closed the connection\n";
          return kRuntimeFailure;
        }
        continue;
      }
      std::cout << *line << "\n" << std::flush;
      if (w.count > 0 && ++seen >= w.count) break;
    }
  } catch (const std::runtime_error& e) {
    std::cerr << "fovea ctl: " << e.what() << "\n";
    return kRuntimeFailure;
  }
  return kOk;
}

}  // namespace

void add_ctl(CLI::App& app, GlobalOptions& g) {
  (void)g;
  auto a = std::make_shared<CtlArgs>();
  auto* cmd = app.add_subcommand("ctl", "send requests to a running `fovea serve` (docs/control-protocol.md)");
  cmd->add_option("--socket", a->socket, "the server's Unix socket (default: $FOVEA_SOCKET)");
  cmd->add_option("--tcp", a->tcp, "the server's loopback TCP address instead")->type_name("HOST:PORT");
  cmd->add_option("--token-file", a->token_file, "file holding the token for --tcp");
  cmd->add_option("--json", a->json_args, "the op's args as a JSON object (merged over positional words)");
  cmd->add_flag("--dry-run", a->dry_run, "validate an edit and report; change nothing");
  cmd->add_flag("--raw", a->raw, "print the whole reply line instead of its result");
  cmd->add_option("--timeout", a->timeout, "seconds to wait for a reply (0 = no limit)")->capture_default_str();
  cmd->prefix_command();  // OP and its words are passed through as they are
  std::string ops;
  for (const auto& u : control::positional_usage()) ops += "\n  " + u;
  cmd->footer(
      "OP [WORDS...] sends one request; `-` sends each JSON line of stdin; `watch [PATTERN...] [--node ID]... "
      "[--count N]` prints events until Ctrl-C.\nPositional words per op (JSON when they parse, else strings):" +
      ops + "\nExit codes: 0 ok, 1 server unreachable or internal error, 2 usage error or request refused.");
  cmd->callback([a, cmd] {
    std::vector<std::string> words = cmd->remaining();
    if (words.empty()) usage("no OP given (try `fovea ctl hello`; `fovea ctl --help` lists the ops)");
    std::string op = words.front();
    words.erase(words.begin());
    if (op == "-") {
      if (!words.empty()) usage("`-` reads requests from stdin and takes no words");
      throw ExitWith{script(*a)};
    }
    if (op == "watch") throw ExitWith{watch(*a, words)};
    throw ExitWith{one_shot(*a, op, words)};
  });
}

}  // namespace fovea::cli
