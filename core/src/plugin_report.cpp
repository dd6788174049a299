#include "mimic/plugin_report.hpp"

#include <charconv>
#include <cstdint>
#include <sstream>

namespace mimic {

std::string escape_field(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '\\':
        out += "\\\\";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::optional<std::string> unescape_field(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '\\') {
      out += s[i];
      continue;
    }
    if (++i == s.size()) return std::nullopt;
    switch (s[i]) {
      case '\\':
        out += '\\';
        break;
      case 't':
        out += '\t';
        break;
      case 'n':
        out += '\n';
        break;
      case 'r':
        out += '\r';
        break;
      default:
        return std::nullopt;
    }
  }
  return out;
}

namespace {

constexpr std::string_view kMagic = "mimic-plugin-report";
constexpr std::string_view kVersion = "1";

// --- writing ------------------------------------------------------------------------------------

class Line {
 public:
  explicit Line(std::string_view tag) : text_(tag) {}
  Line& field(std::string_view s) {
    text_ += '\t';
    text_ += escape_field(s);
    return *this;
  }
  Line& flag(bool b) { return field(b ? "1" : "0"); }
  Line& real(double v) {
    char buf[64];
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    return field(std::string_view(buf, size_t(r.ptr - buf)));
  }
  Line& integer(int64_t v) { return field(std::to_string(v)); }
  Line& opt_real(const std::optional<double>& v) { return v ? real(*v) : field(""); }
  Line& count(size_t n) { return field(std::to_string(n)); }
  std::string str() const { return text_ + '\n'; }

 private:
  std::string text_;
};

void write_default(Line& l, const ParamValue& v) {
  if (std::holds_alternative<std::monostate>(v)) {
    l.field("none");
  } else if (auto* b = std::get_if<bool>(&v)) {
    l.field("bool").flag(*b);
  } else if (auto* i = std::get_if<int64_t>(&v)) {
    l.field("int").integer(*i);
  } else if (auto* d = std::get_if<double>(&v)) {
    l.field("real").real(*d);
  } else if (auto* s = std::get_if<std::string>(&v)) {
    l.field("string").field(*s);
  } else if (auto* ss = std::get_if<std::vector<std::string>>(&v)) {
    l.field("strings").count(ss->size());
    for (const auto& x : *ss) l.field(x);
  } else if (auto* ds = std::get_if<std::vector<double>>(&v)) {
    l.field("reals").count(ds->size());
    for (double x : *ds) l.real(x);
  }
}

const char* path_use_word(PathUse u) {
  switch (u) {
    case PathUse::input:
      return "input";
    case PathUse::output_file:
      return "output_file";
    case PathUse::output_folder:
      return "output_folder";
  }
  return "?";
}

std::string param_line(const ParamSpec& p) {
  Line l("param");
  l.field(p.name)
      .field(to_string(p.type))
      .flag(p.required)
      .field(p.unit)
      .opt_real(p.min)
      .opt_real(p.max)
      .field(p.resource_kind)
      .field(p.doc)
      .field(path_use_word(p.path_use))
      .flag(p.non_empty)
      .count(p.choices.size());
  for (const auto& c : p.choices) l.field(c);
  write_default(l, p.default_value);
  return l.str();
}

std::string port_line(std::string_view tag, const PortSpec& p) {
  return Line(tag)
      .field(p.name)
      .field(p.type)
      .field(p.doc)
      .flag(p.optional)
      .flag(p.droppable)
      .str();
}

// --- reading ------------------------------------------------------------------------------------

// The fields of one record, consumed in order; every accessor fails instead of guessing.
class Fields {
 public:
  static std::optional<Fields> split(std::string_view line) {
    Fields f;
    size_t start = 0;
    for (;;) {
      size_t tab = line.find('\t', start);
      auto field =
          unescape_field(line.substr(start, tab == std::string_view::npos ? tab : tab - start));
      if (!field) return std::nullopt;
      f.f_.push_back(std::move(*field));
      if (tab == std::string_view::npos) break;
      start = tab + 1;
    }
    return f;
  }
  const std::string& tag() const { return f_[0]; }
  bool word(std::string& out) {
    if (i_ >= f_.size()) return false;
    out = f_[i_++];
    return true;
  }
  bool flag(bool& out) {
    std::string w;
    if (!word(w) || (w != "0" && w != "1")) return false;
    out = w == "1";
    return true;
  }
  // A whole field as a number (std::from_chars: locale-independent, nothing left over).
  template <typename T>
  bool number(T& out) {
    std::string w;
    if (!word(w) || w.empty()) return false;
    auto r = std::from_chars(w.data(), w.data() + w.size(), out);
    return r.ec == std::errc() && r.ptr == w.data() + w.size();
  }
  bool real(double& out) { return number(out); }
  bool opt_real(std::optional<double>& out) {
    if (i_ < f_.size() && f_[i_].empty()) {
      ++i_;
      out.reset();
      return true;
    }
    double v = 0;
    if (!real(v)) return false;
    out = v;
    return true;
  }
  bool integer(int64_t& out) { return number(out); }
  // A list length, at most the fields that remain.
  bool count(size_t& out) {
    int64_t n = 0;
    if (!integer(n) || n < 0 || uint64_t(n) > f_.size() - i_) return false;
    out = size_t(n);
    return true;
  }
  bool done() const { return i_ == f_.size(); }

 private:
  Fields() : i_(1) {}
  std::vector<std::string> f_;
  size_t i_;
};

bool read_type(Fields& f, ParamType& out) {
  std::string w;
  if (!f.word(w)) return false;
  for (int t = int(ParamType::boolean); t <= int(ParamType::resource); ++t) {
    if (w == to_string(ParamType(t))) {
      out = ParamType(t);
      return true;
    }
  }
  return false;
}

bool read_default(Fields& f, ParamValue& out) {
  std::string kind;
  if (!f.word(kind)) return false;
  if (kind == "none") {
    out = std::monostate{};
  } else if (kind == "bool") {
    bool b = false;
    if (!f.flag(b)) return false;
    out = b;
  } else if (kind == "int") {
    int64_t i = 0;
    if (!f.integer(i)) return false;
    out = i;
  } else if (kind == "real") {
    double d = 0;
    if (!f.real(d)) return false;
    out = d;
  } else if (kind == "string") {
    std::string s;
    if (!f.word(s)) return false;
    out = std::move(s);
  } else if (kind == "strings") {
    size_t n = 0;
    if (!f.count(n)) return false;
    std::vector<std::string> v(n);
    for (auto& s : v)
      if (!f.word(s)) return false;
    out = std::move(v);
  } else if (kind == "reals") {
    size_t n = 0;
    if (!f.count(n)) return false;
    std::vector<double> v(n);
    for (auto& d : v)
      if (!f.real(d)) return false;
    out = std::move(v);
  } else {
    return false;
  }
  return true;
}

bool read_path_use(Fields& f, PathUse& out) {
  std::string w;
  if (!f.word(w)) return false;
  for (PathUse u : {PathUse::input, PathUse::output_file, PathUse::output_folder}) {
    if (w == path_use_word(u)) {
      out = u;
      return true;
    }
  }
  return false;
}

bool read_param(Fields& f, ParamSpec& p) {
  size_t n = 0;
  if (!f.word(p.name) || !read_type(f, p.type) || !f.flag(p.required) || !f.word(p.unit) ||
      !f.opt_real(p.min) || !f.opt_real(p.max) || !f.word(p.resource_kind) || !f.word(p.doc) ||
      !read_path_use(f, p.path_use) || !f.flag(p.non_empty) || !f.count(n))
    return false;
  p.choices.resize(n);
  for (auto& c : p.choices)
    if (!f.word(c)) return false;
  return read_default(f, p.default_value) && f.done();
}

bool read_port(Fields& f, PortSpec& p) {
  return f.word(p.name) && f.word(p.type) && f.word(p.doc) && f.flag(p.optional) &&
         f.flag(p.droppable) && f.done();
}

// Where `param` records go: the stage or resource declared last.
enum class Owner { none, stage, resource };

// One record into `r`; false when it is malformed or out of place.
bool read_record(Fields& f, PluginReport& r, Owner& owner, bool& have_plugin) {
  const std::string tag = f.tag();
  if (tag == "plugin") {
    if (have_plugin) return false;
    have_plugin = true;
    return f.word(r.name) && f.word(r.doc) && f.word(r.compiler) && f.word(r.role) && f.done();
  }
  if (tag == "stage") {
    std::string name, doc, role;
    if (!f.word(name) || !f.word(doc) || !f.word(role) || !f.done()) return false;
    if (role != "source" && role != "stage") return false;
    StageSpec s;
    s.name(name).doc(doc);
    s.role = role == "source" ? StageRole::source : StageRole::stage;
    r.stages.push_back(std::move(s));
    owner = Owner::stage;
    return true;
  }
  if (tag == "resource") {
    std::string kind, doc;
    if (!f.word(kind) || !f.word(doc) || !f.done()) return false;
    ResourceSpec s;
    s.kind(kind).doc(doc);
    r.resources.push_back(std::move(s));
    owner = Owner::resource;
    return true;
  }
  if (tag == "input" || tag == "output") {
    PortSpec p;
    if (owner != Owner::stage || !read_port(f, p)) return false;
    if (tag == "input")
      r.stages.back().add_input(std::move(p));
    else
      r.stages.back().add_output(std::move(p));
    return true;
  }
  if (tag == "param") {
    ParamSpec p;
    if (owner == Owner::none || !read_param(f, p)) return false;
    if (owner == Owner::stage)
      r.stages.back().add_declared(std::move(p));
    else
      r.resources.back().add_declared(std::move(p));
    return true;
  }
  return false;
}

}  // namespace

std::string describe_for_report(const StageSpec& spec) {
  std::string out = Line("stage")
                        .field(spec.name())
                        .field(spec.doc())
                        .field(spec.role == StageRole::source ? "source" : "stage")
                        .str();
  for (const auto& p : spec.inputs()) out += port_line("input", p);
  for (const auto& p : spec.outputs()) out += port_line("output", p);
  for (const auto& p : spec.params()) out += param_line(p);
  return out;
}

std::string describe_for_report(const ResourceSpec& spec) {
  std::string out = Line("resource").field(spec.kind()).field(spec.doc()).str();
  for (const auto& p : spec.params()) out += param_line(p);
  return out;
}

std::string write_plugin_report(const PluginReport& r) {
  std::string out = Line(kMagic).field(kVersion).str();
  out += Line("plugin").field(r.name).field(r.doc).field(r.compiler).field(r.role).str();
  for (const auto& s : r.stages) out += describe_for_report(s);
  for (const auto& s : r.resources) out += describe_for_report(s);
  out += "end\n";
  return out;
}

std::optional<PluginReport> read_plugin_report(std::string_view text, std::string& why) {
  if (text.size() > kMaxPluginReportBytes) {
    why = "its report is larger than " + std::to_string(kMaxPluginReportBytes) + " bytes";
    return std::nullopt;
  }
  PluginReport r;
  Owner owner = Owner::none;
  bool have_plugin = false, ended = false;
  size_t line_no = 0, start = 0;
  while (start < text.size() && !ended) {
    ++line_no;
    size_t nl = text.find('\n', start);
    if (nl == std::string_view::npos) break;  // a last line without newline is cut short
    std::string_view line = text.substr(start, nl - start);
    start = nl + 1;
    auto f = Fields::split(line);
    bool ok = f.has_value();
    if (ok && line_no == 1) {
      std::string version;
      ok = f->tag() == kMagic && f->word(version) && version == kVersion && f->done();
    } else if (ok && f->tag() == "end") {
      ended = f->done() && have_plugin;
      ok = ended;
    } else if (ok) {
      ok = read_record(*f, r, owner, have_plugin);
    }
    if (!ok) {
      why = "line " + std::to_string(line_no) + " of its report is malformed";
      return std::nullopt;
    }
  }
  if (!ended || start != text.size()) {
    why = "its report is cut short or has text after its end";
    return std::nullopt;
  }
  return r;
}

}  // namespace mimic
