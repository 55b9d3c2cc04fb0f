#include "radcam/core/config.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>
#include <set>

#include <yaml-cpp/yaml.h>

#include "radcam/core/error.h"
#include "radcam/core/file.h"
#include "radcam/core/format.h"

namespace radcam {

struct ConfigDocument::Impl {
  std::string name;
  YAML::Node root;
  std::map<std::string, std::string> origins;  // dotted path -> "file:line" or "--set ..."
};

namespace {

constexpr const char* kDistributionKinds[] = {"uniform", "uniform_int", "normal", "choice"};

std::string Join(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

std::string Index(const std::string& prefix, std::size_t i) {
  return prefix + "[" + std::to_string(i) + "]";
}

// YAML aliases repeat a node without copying it: ten levels of ten aliases are 10^10 values to
// every reader. Counts the values as the readers see them, up to `limit`.
bool WithinSize(const YAML::Node& node, std::size_t limit, std::size_t* count) {
  if (++*count > limit) return false;
  if (node.IsMap()) {
    for (const auto& kv : node) {
      if (!WithinSize(kv.second, limit, count)) return false;
    }
  } else if (node.IsSequence()) {
    for (const auto& item : node) {
      if (!WithinSize(item, limit, count)) return false;
    }
  }
  return true;
}

void RecordOrigins(const YAML::Node& node, const std::string& path, const std::string& file,
                   std::map<std::string, std::string>* origins) {
  if (node.IsMap()) {
    for (const auto& kv : node) {
      const std::string child = Join(path, kv.first.Scalar());
      (*origins)[child] = file + ":" + std::to_string(kv.first.Mark().line + 1);
      RecordOrigins(kv.second, child, file, origins);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      (*origins)[Index(path, i)] = file + ":" + std::to_string(node[i].Mark().line + 1);
      RecordOrigins(node[i], Index(path, i), file, origins);
    }
  }
}

void SetOriginTree(const YAML::Node& node, const std::string& path, const std::string& origin,
                   std::map<std::string, std::string>* origins) {
  (*origins)[path] = origin;
  if (node.IsMap()) {
    for (const auto& kv : node)
      SetOriginTree(kv.second, Join(path, kv.first.Scalar()), origin, origins);
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      SetOriginTree(node[i], Index(path, i), origin, origins);
  }
}

std::string Describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsMap()) return "a map";
  if (node.IsSequence()) return "a list";
  return "'" + node.Scalar() + "'";
}

// Shortest decimal text that reads back as exactly the same double.
std::string Shortest(double v) {
  char buffer[40];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof(buffer), "%.*g", precision, v);
    if (std::strtod(buffer, nullptr) == v) break;
  }
  return buffer;
}

bool ParseDouble(const std::string& text, double* out) {
  if (text.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

bool ParseInt64(const std::string& text, long long* out) {
  if (text.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (end != text.c_str() + text.size() || errno == ERANGE) return false;
  *out = v;
  return true;
}

class Resolver {
 public:
  Resolver(const ConfigDocument::Impl& doc, Rng& rng, std::vector<DrawnValue>* drawn)
      : doc_(doc), rng_(rng), drawn_(drawn) {}

  YAML::Node Copy(const YAML::Node& node, const std::string& path) {
    if (node.IsMap()) {
      if (IsDistribution(node, path)) return Draw(node, path);
      YAML::Node out(YAML::NodeType::Map);
      for (const auto& kv : node)
        out[kv.first.Scalar()] = Copy(kv.second, Join(path, kv.first.Scalar()));
      return out;
    }
    if (node.IsSequence()) {
      YAML::Node out(YAML::NodeType::Sequence);
      for (std::size_t i = 0; i < node.size(); ++i) out.push_back(Copy(node[i], Index(path, i)));
      return out;
    }
    if (node.IsScalar()) return YAML::Node(node.Scalar());
    return YAML::Node(YAML::NodeType::Null);
  }

 private:
  [[noreturn]] void Fail(const std::string& path, const std::string& message) const {
    const auto it = doc_.origins.find(path);
    throw Error((it != doc_.origins.end() ? it->second : doc_.name) + ": " + path + ": " + message);
  }

  bool IsDistribution(const YAML::Node& node, const std::string& path) const {
    int kinds = 0;
    for (const auto& kv : node) {
      for (const char* k : kDistributionKinds) kinds += kv.first.Scalar() == k;
    }
    if (kinds == 0) return false;
    if (kinds > 1)
      Fail(path, "a distribution takes exactly one of uniform, uniform_int, normal, choice");
    for (const auto& kv : node) {
      const std::string& key = kv.first.Scalar();
      bool known = key == "min" || key == "max" || key == "weights";
      for (const char* k : kDistributionKinds) known = known || key == k;
      if (!known) Fail(path, "unknown key '" + key + "' in a distribution");
    }
    return true;
  }

  std::vector<double> Numbers(const YAML::Node& node, const std::string& path,
                              const char* what) const {
    if (!node.IsSequence())
      Fail(path, std::string(what) + " expects a list, got " + Describe(node));
    std::vector<double> out;
    for (const auto& item : node) {
      double v;
      if (!item.IsScalar() || !ParseDouble(item.Scalar(), &v)) {
        Fail(path, std::string(what) + " expects numbers, got " + Describe(item));
      }
      out.push_back(v);
    }
    return out;
  }

  YAML::Node Draw(const YAML::Node& node, const std::string& path) {
    std::string value;
    if (node["uniform"]) {
      const auto ab = Numbers(node["uniform"], path, "uniform");
      if (ab.size() != 2 || ab[0] > ab[1])
        Fail(path, "uniform expects [low, high] with low <= high");
      if (node["min"] || node["max"] || node["weights"])
        Fail(path, "uniform takes no min, max or weights");
      value = Shortest(rng_.Uniform(ab[0], ab[1]));
    } else if (node["uniform_int"]) {
      const auto ab = Numbers(node["uniform_int"], path, "uniform_int");
      if (ab.size() != 2 || ab[0] > ab[1] || ab[0] != std::floor(ab[0]) ||
          ab[1] != std::floor(ab[1])) {
        Fail(path, "uniform_int expects [low, high], integers with low <= high");
      }
      if (node["min"] || node["max"] || node["weights"])
        Fail(path, "uniform_int takes no min, max or weights");
      // Beyond 2^53 doubles skip integers, and the draw would not fit a long long.
      constexpr double kMaxExact = 9007199254740992.0;
      if (std::abs(ab[0]) > kMaxExact || std::abs(ab[1]) > kMaxExact) {
        Fail(path, "uniform_int bounds must be within +-2^53, got [" + Shortest(ab[0]) + ", " +
                       Shortest(ab[1]) + "]");
      }
      const double span = ab[1] - ab[0] + 1;
      value = std::to_string(
          static_cast<long long>(ab[0] + std::min(span - 1, std::floor(rng_.Uniform01() * span))));
    } else if (node["normal"]) {
      const auto ms = Numbers(node["normal"], path, "normal");
      if (ms.size() != 2 || ms[1] < 0) Fail(path, "normal expects [mean, standard deviation >= 0]");
      if (node["weights"]) Fail(path, "normal takes no weights");
      double lo = -INFINITY, hi = INFINITY;
      if (node["min"] && (!node["min"].IsScalar() || !ParseDouble(node["min"].Scalar(), &lo))) {
        Fail(path, "normal: min must be a number, got " + Describe(node["min"]));
      }
      if (node["max"] && (!node["max"].IsScalar() || !ParseDouble(node["max"].Scalar(), &hi))) {
        Fail(path, "normal: max must be a number, got " + Describe(node["max"]));
      }
      if (lo > hi) Fail(path, "normal: min is greater than max");
      double v = 0;
      int tries = 0;
      do {
        if (++tries > 1000) Fail(path, "normal: no draw within [min, max] in 1000 tries");
        v = rng_.Normal(ms[0], ms[1]);
      } while (v < lo || v > hi);
      value = Shortest(v);
    } else {
      const YAML::Node options = node["choice"];
      if (!options.IsSequence() || options.size() == 0)
        Fail(path, "choice expects a non-empty list");
      if (node["min"] || node["max"]) Fail(path, "choice takes no min or max");
      std::vector<double> weights(options.size(), 1.0);
      if (node["weights"]) {
        weights = Numbers(node["weights"], path, "weights");
        if (weights.size() != options.size())
          Fail(path, "choice: as many weights as options needed");
      }
      double total = 0;
      for (double w : weights) {
        if (w < 0) Fail(path, "choice: weights must be >= 0");
        total += w;
      }
      if (!(total > 0)) Fail(path, "choice: weights sum to zero");
      double u = rng_.Uniform01() * total;
      std::size_t pick = 0;
      while (pick + 1 < options.size() && u >= weights[pick]) u -= weights[pick++];
      if (!options[pick].IsScalar()) Fail(path, "choice options must be plain values");
      value = options[pick].Scalar();
    }
    drawn_->push_back({path, value});
    return YAML::Node(value);
  }

  const ConfigDocument::Impl& doc_;
  Rng& rng_;
  std::vector<DrawnValue>* drawn_;
};

bool ContainsDistribution(const YAML::Node& node) {
  if (node.IsMap()) {
    for (const auto& kv : node) {
      for (const char* k : kDistributionKinds) {
        if (kv.first.Scalar() == k) return true;
      }
      if (ContainsDistribution(kv.second)) return true;
    }
  } else if (node.IsSequence()) {
    for (const auto& item : node) {
      if (ContainsDistribution(item)) return true;
    }
  }
  return false;
}

class Reader final : public Archive {
 public:
  explicit Reader(const ConfigDocument::Impl& doc) : doc_(doc) {
    YAML::Node root = doc.root;
    if (root.IsNull() || !root.IsDefined()) root = YAML::Node(YAML::NodeType::Map);
    if (!root.IsMap())
      throw Error(doc.name + ": expected a map of keys at the top, got " + Describe(root));
    stack_.push_back({root, "", {}});
  }

  void Visit(const char* key, double* value) override {
    if (const YAML::Node n = Child(key)) *value = AsDouble(n, Join(Top().path, key));
  }
  void Visit(const char* key, int* value) override {
    if (const YAML::Node n = Child(key)) {
      long long v;
      if (!n.IsScalar() || !ParseInt64(n.Scalar(), &v) || v < INT32_MIN || v > INT32_MAX) {
        Fail(Join(Top().path, key), "expected an integer, got " + Describe(n));
      }
      *value = static_cast<int>(v);
    }
  }
  void Visit(const char* key, std::uint64_t* value) override {
    if (const YAML::Node n = Child(key)) {
      const std::string path = Join(Top().path, key);
      if (!n.IsScalar() || n.Scalar().empty() || n.Scalar()[0] == '-') {
        Fail(path, "expected a non-negative integer, got " + Describe(n));
      }
      errno = 0;
      char* end = nullptr;
      const unsigned long long v = std::strtoull(n.Scalar().c_str(), &end, 10);
      if (end != n.Scalar().c_str() + n.Scalar().size() || errno == ERANGE) {
        Fail(path, "expected a non-negative integer, got " + Describe(n));
      }
      *value = v;
    }
  }
  void Visit(const char* key, bool* value) override {
    if (const YAML::Node n = Child(key)) {
      const std::string s = n.IsScalar() ? n.Scalar() : "";
      if (s == "true" || s == "True") {
        *value = true;
      } else if (s == "false" || s == "False") {
        *value = false;
      } else {
        Fail(Join(Top().path, key), "expected true or false, got " + Describe(n));
      }
    }
  }
  void Visit(const char* key, std::string* value) override {
    if (const YAML::Node n = Child(key)) {
      if (!n.IsScalar()) Fail(Join(Top().path, key), "expected a text value, got " + Describe(n));
      *value = n.Scalar();
    }
  }
  void Visit(const char* key, std::vector<double>* value) override {
    if (const YAML::Node n = Child(key)) {
      const std::string path = Join(Top().path, key);
      if (!n.IsSequence()) Fail(path, "expected a list of numbers, got " + Describe(n));
      value->clear();
      for (std::size_t i = 0; i < n.size(); ++i) value->push_back(AsDouble(n[i], Index(path, i)));
    }
  }
  void Visit(const char* key, std::vector<std::string>* value) override {
    if (const YAML::Node n = Child(key)) {
      const std::string path = Join(Top().path, key);
      if (!n.IsSequence()) Fail(path, "expected a list, got " + Describe(n));
      value->clear();
      for (std::size_t i = 0; i < n.size(); ++i) {
        if (!n[i].IsScalar()) Fail(Index(path, i), "expected a text value, got " + Describe(n[i]));
        value->push_back(n[i].Scalar());
      }
    }
  }
  void Visit(const char* key, std::vector<Eigen::Vector2d>* value) override {
    if (const YAML::Node n = Child(key)) {
      const std::string path = Join(Top().path, key);
      if (!n.IsSequence()) Fail(path, "expected a list of [x, y] points, got " + Describe(n));
      value->clear();
      for (std::size_t i = 0; i < n.size(); ++i) {
        if (!n[i].IsSequence() || n[i].size() != 2) {
          Fail(Index(path, i), "expected a point [x, y], got " + Describe(n[i]));
        }
        value->emplace_back(AsDouble(n[i][0], Index(path, i)), AsDouble(n[i][1], Index(path, i)));
      }
    }
  }
  void Visit(const char* key, Eigen::Vector3d* value) override {
    if (const YAML::Node n = Child(key)) {
      const std::string path = Join(Top().path, key);
      if (!n.IsSequence() || n.size() != 3) Fail(path, "expected [x, y, z], got " + Describe(n));
      for (int i = 0; i < 3; ++i) (*value)[i] = AsDouble(n[i], Index(path, i));
    }
  }
  void Visit(const char* key, Eigen::Matrix4d* value) override {
    if (const YAML::Node n = Child(key)) {
      const std::string path = Join(Top().path, key);
      if (!n.IsSequence() || n.size() != 4)
        Fail(path, "expected 4 rows of 4 numbers, got " + Describe(n));
      for (int r = 0; r < 4; ++r) {
        const YAML::Node row = n[r];
        if (!row.IsSequence() || row.size() != 4) {
          Fail(Index(path, r), "expected a row of 4 numbers, got " + Describe(row));
        }
        for (int c = 0; c < 4; ++c) (*value)(r, c) = AsDouble(row[c], Index(Index(path, r), c));
      }
    }
  }
  void Required(const char* key) override { required_ = key; }
  bool is_reader() const override { return true; }

  void Finish() {
    CheckUnknownKeys();
    stack_.pop_back();
  }

 protected:
  void VisitEnumName(const char* key, std::string* name,
                     const std::vector<std::string>& allowed) override {
    if (const YAML::Node n = Child(key)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      if (!n.IsScalar())
        Fail(Join(Top().path, key), "expected one of " + list + "; got " + Describe(n));
      for (const auto& a : allowed) {
        if (a == n.Scalar()) {
          *name = a;
          return;
        }
      }
      Fail(Join(Top().path, key), "expected one of " + list + "; got " + Describe(n));
    }
  }
  bool BeginMap(const char* key) override {
    const YAML::Node n = Child(key);
    if (!n) return false;
    const std::string path = Join(Top().path, key);
    if (!n.IsMap()) Fail(path, "expected a map of keys, got " + Describe(n));
    stack_.push_back({n, path, {}});
    return true;
  }
  void EndMap() override { Finish(); }
  bool BeginList(const char* key, std::size_t* size) override {
    const YAML::Node n = Child(key);
    if (!n) return false;
    const std::string path = Join(Top().path, key);
    if (!n.IsSequence()) Fail(path, "expected a list, got " + Describe(n));
    *size = n.size();
    lists_.push_back({n, path});
    return true;
  }
  void BeginItem(std::size_t index) override {
    const auto& [list, path] = lists_.back();
    const YAML::Node item = list[index];
    if (!item.IsMap()) Fail(Index(path, index), "expected a map of keys, got " + Describe(item));
    stack_.push_back({item, Index(path, index), {}});
  }
  void EndItem() override { Finish(); }
  void EndList() override { lists_.pop_back(); }

 private:
  std::vector<std::pair<YAML::Node, std::string>> lists_;
  struct Frame {
    YAML::Node node;
    std::string path;
    std::set<std::string> known;
  };

  Frame& Top() { return stack_.back(); }

  // The child node, or an invalid node when absent (after checking Required()).
  YAML::Node Child(const char* key) {
    Frame& top = Top();
    top.known.insert(key);
    const bool required = required_ == key;
    required_.clear();
    const YAML::Node& parent = top.node;
    const YAML::Node child = parent[key];
    if (required && (!child.IsDefined() || child.IsNull())) {
      const auto it = doc_.origins.find(top.path);
      throw Error((it != doc_.origins.end() ? it->second : doc_.name) + ": " +
                  (top.path.empty() ? "" : top.path + ": ") + "missing required key '" + key + "'");
    }
    if (!child.IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
    return child;
  }

  double AsDouble(const YAML::Node& n, const std::string& path) {
    double v;
    if (!n.IsScalar() || !ParseDouble(n.Scalar(), &v)) {
      Fail(path, "expected a finite number, got " + Describe(n));
    }
    return v;
  }

  void CheckUnknownKeys() {
    const Frame& top = Top();
    for (const auto& kv : top.node) {
      const std::string& key = kv.first.Scalar();
      if (top.known.count(key)) continue;
      std::string known;
      for (const auto& k : top.known) known += (known.empty() ? "" : ", ") + k;
      Fail(Join(top.path, key), "unknown key '" + key + "'" +
                                    (top.path.empty() ? "" : " in " + top.path) +
                                    " (known keys: " + known + ")");
    }
  }

  [[noreturn]] void Fail(const std::string& path, const std::string& message) {
    const auto it = doc_.origins.find(path);
    throw Error((it != doc_.origins.end() ? it->second : doc_.name) + ": " + path + ": " + message);
  }

  const ConfigDocument::Impl& doc_;
  std::vector<Frame> stack_;
  std::string required_;
};

class Writer final : public Archive {
 public:
  Writer() { out_ << YAML::BeginMap; }
  std::string Finish() {
    out_ << YAML::EndMap;
    return std::string(out_.c_str()) + "\n";
  }

  void Visit(const char* key, double* v) override {
    out_ << YAML::Key << key << YAML::Value << Shortest(*v);
  }
  void Visit(const char* key, int* v) override { out_ << YAML::Key << key << YAML::Value << *v; }
  void Visit(const char* key, std::uint64_t* v) override {
    out_ << YAML::Key << key << YAML::Value << std::to_string(*v);
  }
  void Visit(const char* key, bool* v) override {
    out_ << YAML::Key << key << YAML::Value << (*v ? "true" : "false");
  }
  void Visit(const char* key, std::string* v) override {
    out_ << YAML::Key << key << YAML::Value << YAML::DoubleQuoted << *v;
  }
  void Visit(const char* key, std::vector<double>* v) override {
    out_ << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (double x : *v) out_ << Shortest(x);
    out_ << YAML::EndSeq;
  }
  void Visit(const char* key, std::vector<std::string>* v) override {
    out_ << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (const auto& s : *v) out_ << YAML::DoubleQuoted << s;
    out_ << YAML::EndSeq;
  }
  void Visit(const char* key, std::vector<Eigen::Vector2d>* v) override {
    out_ << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (const auto& p : *v)
      out_ << YAML::Flow << YAML::BeginSeq << Shortest(p.x()) << Shortest(p.y()) << YAML::EndSeq;
    out_ << YAML::EndSeq;
  }
  void Visit(const char* key, Eigen::Vector3d* v) override {
    out_ << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq << Shortest(v->x())
         << Shortest(v->y()) << Shortest(v->z()) << YAML::EndSeq;
  }
  void Visit(const char* key, Eigen::Matrix4d* v) override {
    out_ << YAML::Key << key << YAML::Value << YAML::BeginSeq;
    for (int r = 0; r < 4; ++r) {
      out_ << YAML::Flow << YAML::BeginSeq;
      for (int c = 0; c < 4; ++c) out_ << Shortest((*v)(r, c));
      out_ << YAML::EndSeq;
    }
    out_ << YAML::EndSeq;
  }
  void Required(const char*) override {}
  bool is_reader() const override { return false; }

 protected:
  void VisitEnumName(const char* key, std::string* name, const std::vector<std::string>&) override {
    out_ << YAML::Key << key << YAML::Value << *name;
  }
  bool BeginMap(const char* key) override {
    out_ << YAML::Key << key << YAML::Value << YAML::BeginMap;
    return true;
  }
  void EndMap() override { out_ << YAML::EndMap; }
  bool BeginList(const char* key, std::size_t*) override {
    out_ << YAML::Key << key << YAML::Value << YAML::BeginSeq;
    return true;
  }
  void BeginItem(std::size_t) override { out_ << YAML::BeginMap; }
  void EndItem() override { out_ << YAML::EndMap; }
  void EndList() override { out_ << YAML::EndSeq; }

 private:
  YAML::Emitter out_;
};

}  // namespace

ConfigDocument ConfigDocument::FromString(const std::string& text, const std::string& name) {
  auto impl = std::make_shared<Impl>();
  impl->name = name;
  try {
    impl->root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw Error(name + ":" + std::to_string(e.mark.line + 1) + ":" +
                std::to_string(e.mark.column + 1) + ": YAML syntax error: " + e.msg);
  }
  std::size_t count = 0;
  if (!WithinSize(impl->root, kMaxConfigValues, &count)) {
    throw Error(name + ": more than " + std::to_string(kMaxConfigValues) +
                " values once its aliases (*name) are expanded");
  }
  RecordOrigins(impl->root, "", name, &impl->origins);
  return ConfigDocument(impl);
}

ConfigDocument ConfigDocument::FromFile(const std::string& path) {
  return FromString(ReadWholeFile(path), path);
}

void ConfigDocument::Override(const std::string& assignment) {
  const std::size_t eq = assignment.find('=');
  const std::string origin = "--set " + assignment;
  if (eq == std::string::npos || eq == 0) {
    throw Error(origin + ": expected key.path=value");
  }
  const std::string path = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  YAML::Node value;
  try {
    value = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw Error(origin + ": the value is not valid YAML: " + e.msg);
  }
  if (!value.IsDefined() || value.IsNull()) throw Error(origin + ": the value is empty");

  // Copy on write: documents share their Impl after Resolve.
  auto impl = std::make_shared<Impl>(*impl_);
  impl->root = YAML::Clone(impl_->root);
  if (!impl->root.IsMap()) impl->root = YAML::Node(YAML::NodeType::Map);
  YAML::Node current = impl->root;
  std::string walked;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    const std::string part =
        path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (part.empty()) throw Error(origin + ": empty key in '" + path + "'");
    walked = Join(walked, part);
    if (dot == std::string::npos) {
      current[part] = value;
      break;
    }
    YAML::Node next = current[part];
    if (!next.IsDefined() || next.IsNull()) {
      current[part] = YAML::Node(YAML::NodeType::Map);
      next = current[part];
    } else if (!next.IsMap()) {
      throw Error(origin + ": '" + walked + "' is " + Describe(next) + ", not a map of keys");
    }
    current.reset(next);
    start = dot + 1;
  }
  for (auto it = impl->origins.begin(); it != impl->origins.end();) {
    const std::string& p = it->first;
    const bool below = p.size() > path.size() && p.compare(0, path.size(), path) == 0 &&
                       (p[path.size()] == '.' || p[path.size()] == '[');
    it = below ? impl->origins.erase(it) : std::next(it);
  }
  SetOriginTree(value, path, origin, &impl->origins);
  impl_ = impl;
}

ConfigDocument ConfigDocument::Resolve(Rng& rng, std::vector<DrawnValue>* drawn) const {
  auto impl = std::make_shared<Impl>();
  impl->name = impl_->name;
  impl->origins = impl_->origins;
  Resolver resolver(*impl_, rng, drawn);
  impl->root = resolver.Copy(impl_->root, "");
  return ConfigDocument(impl);
}

std::optional<std::string> ConfigDocument::ScalarAt(const std::string& path) const {
  YAML::Node current = YAML::Clone(impl_->root);
  std::size_t start = 0;
  while (true) {
    if (!current.IsMap()) return std::nullopt;
    const std::size_t dot = path.find('.', start);
    const std::string part =
        path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    const YAML::Node& parent = current;
    YAML::Node next = parent[part];
    if (!next.IsDefined()) return std::nullopt;
    current.reset(next);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  if (!current.IsScalar()) return std::nullopt;
  return current.Scalar();
}

bool ConfigDocument::HasDistributions() const { return ContainsDistribution(impl_->root); }

std::unique_ptr<Archive> ConfigDocument::MakeReader() const {
  return std::make_unique<Reader>(*impl_);
}

void ConfigDocument::FinishReader(Archive* reader) { static_cast<Reader*>(reader)->Finish(); }

std::string ConfigDocument::OriginOf(const std::string& path) const {
  std::string p = path;
  while (!p.empty()) {
    const auto it = impl_->origins.find(p);
    if (it != impl_->origins.end()) return it->second;
    const std::size_t cut = p.find_last_of(".[");
    if (cut == std::string::npos) break;
    p = p.substr(0, cut);
  }
  return impl_->name;
}

void ConfigDocument::ThrowInvalid(const Validator& failed) const {
  throw Error(OriginOf(failed.key()) + ": " + failed.message());
}

const std::string& ConfigDocument::name() const { return impl_->name; }

std::string ToYaml(const std::function<void(Archive*)>& serialize) {
  Writer writer;
  serialize(&writer);
  return writer.Finish();
}

}  // namespace radcam
