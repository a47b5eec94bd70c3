// Loading graph files: strict JSON, includes with overrides and removals, ${name} placeholders,
// --set overrides. Every problem found is collected; validation (graph_validate.cpp) follows.
#include <algorithm>
#include <fstream>
#include <regex>
#include <sstream>

#include "engine/graph.hpp"

namespace fovea {

namespace fs = std::filesystem;

namespace {

const std::set<std::string> kTopKeys{"fovea", "name", "doc", "args", "include", "remove", "nodes", "edges"};
const std::set<std::string> kNodeKeys{"type", "params", "doc"};

struct Loader {
  const LoadOptions& options;
  Diagnostics& errors;
  std::vector<std::string> stack;  // canonical paths of files being loaded (include cycles)

  void error(const std::string& file, std::string pointer, std::string message, int line = 0, int col = 0) {
    errors.push_back({file, std::move(pointer), std::move(message), line, col});
  }

  // Replaces "${name}" placeholders: a whole string becomes the argument's JSON value; inside a
  // longer string the argument's text is spliced in.
  void substitute(json& v, const std::map<std::string, json>& args, const std::string& file, const std::string& ptr) {
    static const std::regex whole(R"(^\$\{([A-Za-z_][A-Za-z0-9_]*)\}$)");
    static const std::regex part(R"(\$\{([A-Za-z_][A-Za-z0-9_]*)\})");
    if (v.is_string()) {
      std::string s = v.get<std::string>();
      std::smatch m;
      if (std::regex_match(s, m, whole)) {
        auto it = args.find(m[1]);
        if (it == args.end()) return missing(m[1], file, ptr);
        v = it->second;
        return;
      }
      std::string out;
      auto begin = s.cbegin();
      bool changed = false;
      for (std::sregex_iterator i(s.begin(), s.end(), part), end; i != end; ++i) {
        out.append(begin, s.cbegin() + i->position());
        auto it = args.find((*i)[1]);
        if (it == args.end()) return missing((*i)[1], file, ptr);
        out += it->second.is_string() ? it->second.get<std::string>() : it->second.dump();
        begin = s.cbegin() + i->position() + i->length();
        changed = true;
      }
      if (changed) {
        out.append(begin, s.cend());
        v = out;
      }
    } else if (v.is_object()) {
      for (auto& [k, e] : v.items()) substitute(e, args, file, ptr + "/" + pointer_escape(k));
    } else if (v.is_array()) {
      for (size_t i = 0; i < v.size(); ++i) substitute(v[i], args, file, ptr + "/" + std::to_string(i));
    }
  }
  void missing(const std::string& name, const std::string& file, const std::string& ptr) {
    error(file, ptr, "no value for placeholder ${" + name + "}: pass --arg " + name +
                         "=VALUE or give it a default in \"args\"");
  }

  bool read_file(const fs::path& path, std::string& text) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return false;
    std::ostringstream ss;
    ss << in.rdbuf();
    text = ss.str();
    return true;
  }

  // Loads one file into `g`. Returns false when the file could not be read or parsed at all.
  bool load_text(std::string_view text, const std::string& file, const fs::path& dir, GraphSpec& g,
                 std::map<std::string, json> args) {
    json doc;
    std::vector<JsonError> jerr;
    if (!parse_json_strict(text, doc, jerr)) {
      for (const auto& e : jerr) error(file, e.pointer, e.message, e.line, e.column);
      if (doc.is_null()) return false;
    }
    if (!doc.is_object()) {
      error(file, "", "a graph file must be a JSON object with \"fovea\": 1");
      return false;
    }
    for (const auto& [k, v] : doc.items())
      if (!kTopKeys.contains(k)) error(file, "/" + pointer_escape(k), "unknown key \"" + k + "\" (known: fovea, name, doc, args, include, remove, nodes, edges)");
    if (!doc.contains("fovea")) error(file, "", "missing \"fovea\": 1 (the graph format version)");
    else if (doc["fovea"] != kGraphFormatVersion)
      error(file, "/fovea", "unsupported graph format version " + doc["fovea"].dump() + " (this Fovea reads 1)");

    // Placeholder defaults: the file's own, overridden by the caller's.
    if (doc.contains("args")) {
      if (!doc["args"].is_object()) error(file, "/args", "\"args\" must be an object of placeholder defaults");
      else
        for (const auto& [k, v] : doc["args"].items()) args.try_emplace(k, v);
    }
    for (const char* key : {"include", "remove", "nodes", "edges", "name"})
      if (doc.contains(key)) substitute(doc[key], args, file, std::string("/") + key);

    if (doc.contains("name") && doc["name"].is_string() && g.name.empty()) g.name = doc["name"];

    // Includes first, in order; their nodes are then overridden by this file.
    if (doc.contains("include")) {
      const json& inc = doc["include"];
      if (!inc.is_array()) error(file, "/include", "\"include\" must be an array of file names");
      else
        for (size_t i = 0; i < inc.size(); ++i) {
          std::string ptr = "/include/" + std::to_string(i);
          if (!inc[i].is_string()) {
            error(file, ptr, "an include must be a file name string");
            continue;
          }
          include(dir / inc[i].get<std::string>(), inc[i].get<std::string>(), file, ptr, g, args);
        }
    }
    if (doc.contains("remove")) {
      const json& rem = doc["remove"];
      if (!rem.is_array()) error(file, "/remove", "\"remove\" must be an array of node ids");
      else
        for (size_t i = 0; i < rem.size(); ++i) {
          std::string ptr = "/remove/" + std::to_string(i);
          if (!rem[i].is_string() || !g.nodes.erase(rem[i].get<std::string>())) {
            error(file, ptr, "cannot remove " + rem[i].dump() + ": no included node has that id");
            continue;
          }
          std::string id = rem[i];
          std::erase_if(g.edges, [&](const EdgeDecl& e) { return e.from.node == id || e.to.node == id; });
        }
    }
    if (doc.contains("nodes")) nodes(doc["nodes"], file, dir, g);
    if (doc.contains("edges")) edges(doc["edges"], file, g);
    return true;
  }

  void include(const fs::path& path, const std::string& as_written, const std::string& file, const std::string& ptr,
               GraphSpec& g, const std::map<std::string, json>& args) {
    std::error_code ec;
    fs::path canon = fs::weakly_canonical(path, ec);
    std::string key = ec ? path.string() : canon.string();
    for (size_t i = 0; i < stack.size(); ++i)
      if (stack[i] == key) {
        std::string chain;
        for (size_t j = i; j < stack.size(); ++j) chain += fs::path(stack[j]).filename().string() + " → ";
        error(file, ptr, "include cycle: " + chain + fs::path(key).filename().string());
        return;
      }
    std::string text;
    // Only regular files: a FIFO or a device (/dev/stdin) would block the loader.
    if (!fs::is_regular_file(path, ec) || !read_file(path, text)) {
      error(file, ptr, "cannot read include \"" + as_written + "\" (" + path.lexically_normal().string() +
                           (fs::exists(path, ec) && !fs::is_regular_file(path, ec) ? ": not a regular file)" : ")"));
      return;
    }
    stack.push_back(key);
    load_text(text, path.lexically_normal().string(), path.parent_path(), g, args);
    stack.pop_back();
  }

  void nodes(const json& nodes, const std::string& file, const fs::path& dir, GraphSpec& g) {
    if (!nodes.is_object()) return error(file, "/nodes", "\"nodes\" must be an object keyed by node id");
    for (const auto& [id, n] : nodes.items()) {
      std::string ptr = "/nodes/" + pointer_escape(id);
      if (id.empty() || id.find('.') != std::string::npos)
        error(file, ptr, "node id \"" + id + "\" must be non-empty and contain no '.' (edges name ports as node.port)");
      if (!n.is_object()) {
        error(file, ptr, "a node must be an object with \"type\" and \"params\"");
        continue;
      }
      for (const auto& [k, v] : n.items())
        if (!kNodeKeys.contains(k)) error(file, ptr + "/" + pointer_escape(k), "unknown key \"" + k + "\" in a node (known: type, params, doc)");
      if (n.contains("type") && !n["type"].is_string()) {
        error(file, ptr + "/type", "\"type\" must be a string naming a node type");
        continue;
      }
      if (n.contains("params") && !n["params"].is_object()) {
        error(file, ptr + "/params", "\"params\" must be an object");
        continue;
      }
      auto it = g.nodes.find(id);
      bool override_node = it != g.nodes.end() && (!n.contains("type") || n["type"] == it->second.type);
      if (!override_node) {
        if (!n.contains("type")) {
          error(file, ptr, "node \"" + id + "\" has no \"type\" (only a node overriding an included one may omit it)");
          continue;
        }
        NodeDecl d;
        d.id = id;
        d.type = n["type"];
        d.file = file;
        d.pointer = ptr;
        d.base_dir = dir;
        g.nodes[id] = std::move(d);  // a new node, or one whose type changed: replaced whole
        it = g.nodes.find(id);
      }
      NodeDecl& d = it->second;
      if (n.contains("params"))
        for (const auto& [k, v] : n["params"].items()) {
          d.params[k] = v;
          d.param_origin[k] = {file, ptr + "/params/" + pointer_escape(k), dir};
        }
    }
  }

  void edges(const json& edges, const std::string& file, GraphSpec& g) {
    if (!edges.is_array()) return error(file, "/edges", "\"edges\" must be an array of [\"node.port\", \"node.port\"] pairs");
    for (size_t i = 0; i < edges.size(); ++i) {
      std::string ptr = "/edges/" + std::to_string(i);
      const json& e = edges[i];
      if (!e.is_array() || e.size() != 2 || !e[0].is_string() || !e[1].is_string()) {
        error(file, ptr, "an edge must be a pair [\"node.port\", \"node.port\"], got " + e.dump());
        continue;
      }
      PortRef refs[2];
      bool ok = true;
      for (int k = 0; k < 2; ++k) {
        std::string s = e[static_cast<size_t>(k)];
        auto dot = s.find('.');
        if (dot == std::string::npos || dot == 0 || dot + 1 == s.size() || s.find('.', dot + 1) != std::string::npos) {
          error(file, ptr + "/" + std::to_string(k), "\"" + s + "\" is not of the form node.port");
          ok = false;
          continue;
        }
        refs[k] = {s.substr(0, dot), s.substr(dot + 1)};
      }
      // Edges are a set: the same edge again (a part included through two files) adds nothing.
      auto same = [&](const EdgeDecl& d) { return d.from.str() == refs[0].str() && d.to.str() == refs[1].str(); };
      if (ok && std::none_of(g.edges.begin(), g.edges.end(), same)) g.edges.push_back({refs[0], refs[1], file, ptr});
    }
  }

  void apply_sets(GraphSpec& g) {
    for (const auto& [key, value] : options.sets) {
      auto dot = key.find('.');
      if (dot == std::string::npos) {
        error("--set", "", "\"" + key + "\" is not of the form node.param=value");
        continue;
      }
      std::string node = key.substr(0, dot), param = key.substr(dot + 1);
      auto it = g.nodes.find(node);
      if (it == g.nodes.end()) {
        error("--set", "", "no node \"" + node + "\" in the graph (from --set " + key + ")");
        continue;
      }
      it->second.params[param] = value;
      it->second.param_origin[param] = {"--set", "/nodes/" + pointer_escape(node) + "/params/" + pointer_escape(param),
                                        fs::current_path()};
    }
  }
};

}  // namespace

LoadResult load_graph_text(std::string_view text, const std::string& file_name, const fs::path& base_dir,
                           const LoadOptions& options) {
  LoadResult r;
  Loader l{options, r.errors, {}};
  std::error_code ec;
  if (!file_name.empty()) l.stack.push_back(fs::weakly_canonical(base_dir / fs::path(file_name).filename(), ec).string());
  r.graph.file = file_name;
  r.graph.args = options.args;
  if (l.load_text(text, file_name, base_dir, r.graph, options.args)) l.apply_sets(r.graph);
  return r;
}

LoadResult load_graph_file(const fs::path& file, const LoadOptions& options) {
  LoadResult r;
  Loader l{options, r.errors, {}};
  std::string text;
  r.graph.file = file.string();
  r.graph.args = options.args;
  if (!l.read_file(file, text)) {
    r.errors.push_back({file.string(), "", "cannot read graph file (" + std::string(fs::exists(file) ? "permission denied or not a file" : "no such file") + ")"});
    return r;
  }
  std::error_code ec;
  l.stack.push_back(fs::weakly_canonical(file, ec).string());
  fs::path dir = file.parent_path().empty() ? fs::current_path() : fs::absolute(file.parent_path());
  if (l.load_text(text, file.string(), dir, r.graph, options.args)) l.apply_sets(r.graph);
  return r;
}

LoadResult load_and_validate(const fs::path& file, const Registry& registry, const LoadOptions& options) {
  LoadResult r = load_graph_file(file, options);
  if (r.ok()) r.errors = validate_graph(r.graph, registry);
  return r;
}

json GraphSpec::to_json() const {
  json j = {{"fovea", kGraphFormatVersion}, {"name", name}, {"nodes", json::object()}, {"edges", json::array()}};
  for (const auto& [id, n] : nodes) j["nodes"][id] = {{"type", n.type}, {"params", n.params}};
  for (const auto& e : edges) j["edges"].push_back({e.from.str(), e.to.str()});
  return j;
}

}  // namespace fovea
