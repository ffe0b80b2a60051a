// drillbond upgrade MODEL [-o FILE]: every legacy MultiSpanBha element rewritten as the equivalent Bha
// tool list (app/model_upgrade.h). tinyxml2 reads the elements (attribute order, lines); the new element
// replaces the old one's bytes in the text, so comments and layout elsewhere stay as they were.
#include <tinyxml2.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include "app/commands.h"
#include "app/model_upgrade.h"
#include "app/output.h"
#include "components/bha.h"
#include "components/multi_span_bha.h"
#include "xml/component_children.h"
#include "xml/units.h"

namespace drillbond::app {

namespace {

constexpr int kUpgradeMaxNumbered = 4;  // MultiSpanBha's sections and stabilizers
constexpr std::size_t kUpgradeLineWidth = 120;

// The bytes [begin, end) of one <component> element of the file and the line it starts on.
struct ComponentSpan {
  std::size_t begin = 0, end = std::string::npos;
  int line = 1;
};

// Every <component> element of `text` in document order; comments, CDATA and declarations skipped.
std::vector<ComponentSpan> component_spans(const std::string& text) {
  std::vector<ComponentSpan> out;
  std::vector<std::size_t> open;
  int line = 1;
  std::size_t counted = 0;
  const auto line_at = [&](std::size_t i) {
    line += static_cast<int>(std::count(text.begin() + static_cast<std::ptrdiff_t>(counted),
                                        text.begin() + static_cast<std::ptrdiff_t>(i), '\n'));
    counted = i;
    return line;
  };
  const auto skip_to = [&](std::size_t from, const char* close) {
    const auto e = text.find(close, from);
    return e == std::string::npos ? text.size() : e + std::char_traits<char>::length(close);
  };
  std::size_t i = 0;
  while ((i = text.find('<', i)) != std::string::npos) {
    if (text.compare(i, 4, "<!--") == 0) {
      i = skip_to(i + 4, "-->");
      continue;
    }
    if (text.compare(i, 9, "<![CDATA[") == 0) {
      i = skip_to(i + 9, "]]>");
      continue;
    }
    if (i + 1 < text.size() && (text[i + 1] == '?' || text[i + 1] == '!')) {
      i = skip_to(i + 2, ">");
      continue;
    }
    std::size_t j = i + 1;
    char quote = 0;
    for (; j < text.size() && (quote || text[j] != '>'); ++j) {
      if (quote) {
        if (text[j] == quote) quote = 0;
      } else if (text[j] == '"' || text[j] == '\'') {
        quote = text[j];
      }
    }
    if (j >= text.size()) break;
    const bool closing = text[i + 1] == '/', self_closing = text[j - 1] == '/';
    const std::size_t name_at = i + (closing ? 2 : 1);
    std::size_t name_end = name_at;
    while (name_end < j && !std::isspace(static_cast<unsigned char>(text[name_end])) && text[name_end] != '/')
      ++name_end;
    if (text.compare(name_at, name_end - name_at, "component") == 0 && name_end - name_at == 9) {
      if (closing) {
        if (!open.empty()) {
          out[open.back()].end = j + 1;
          open.pop_back();
        }
      } else {
        out.push_back({i, self_closing ? j + 1 : std::string::npos, line_at(i)});
        if (!self_closing) open.push_back(out.size() - 1);
      }
    }
    i = j + 1;
  }
  return out;
}

void collect_components(const tinyxml2::XMLElement* e, std::vector<const tinyxml2::XMLElement*>& out) {
  for (; e; e = e->NextSiblingElement()) {
    if (std::string(e->Name()) == "component") out.push_back(e);
    collect_components(e->FirstChildElement(), out);
  }
}

std::string trimmed(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return {};
  return s.substr(a, s.find_last_not_of(" \t\r\n") - a + 1);
}

std::optional<double> plain_number(const std::string& text) {
  const std::string t = trimmed(text);
  if (t.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (end != t.c_str() + t.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.15g", v);
  return buf;
}

bool plain_name(const std::string& s) {
  if (s.empty() || std::isdigit(static_cast<unsigned char>(s[0]))) return false;
  return std::all_of(s.begin(), s.end(),
                     [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

std::string xml_escaped(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// A distance along the BHA as text: a sum of signed expressions (parameters, as written) and a number
// [m], so that a piece of a section split at a stabilizer keeps following the parameters it came from.
struct DistanceSum {
  std::vector<std::pair<double, std::string>> terms;  // (sign, expression)
  double number = 0;
};

DistanceSum distance_of(const std::string& text) {
  const xml::SplitQuantity q = xml::split_unit(text);
  const double factor = q.unit.empty() ? 1.0 : xml::find_unit(q.unit)->to_si;  // lengths are declared in m
  DistanceSum d;
  const std::string e = trimmed(q.expression);
  if (const auto v = plain_number(e)) {
    d.number = *v * factor;
  } else {
    d.terms.push_back({1.0, factor == 1.0 ? e : "(" + e + ") * " + number_text(factor)});
  }
  return d;
}

DistanceSum distance_sum(DistanceSum a, const DistanceSum& b, double sign) {
  a.number += sign * b.number;
  for (const auto& term : b.terms) {
    const auto twin =
        std::find_if(a.terms.begin(), a.terms.end(), [&term](const auto& t) { return t.second == term.second; });
    if (twin != a.terms.end() && twin->first == -sign * term.first) a.terms.erase(twin);
    else a.terms.push_back({sign * term.first, term.second});
  }
  return a;
}

std::string distance_text(const DistanceSum& d) {
  if (d.terms.empty()) return number_text(d.number);
  if (d.terms.size() == 1 && d.terms[0].first > 0 && d.number == 0.0) return d.terms[0].second;
  std::vector<std::pair<bool, std::string>> parts;  // (negative, text)
  for (const auto& [s, e] : d.terms)
    if (s > 0) parts.push_back({false, plain_name(e) ? e : "(" + e + ")"});
  if (d.number > 0) parts.push_back({false, number_text(d.number)});
  for (const auto& [s, e] : d.terms)
    if (s < 0) parts.push_back({true, plain_name(e) ? e : "(" + e + ")"});
  if (d.number < 0) parts.push_back({true, number_text(-d.number)});
  std::string out;
  for (std::size_t k = 0; k < parts.size(); ++k)
    out += k == 0 ? (parts[k].first ? "-" : "") + parts[k].second : (parts[k].first ? " - " : " + ") + parts[k].second;
  return out;
}

// `<tag a="1" b="2"/>` (or open with `>` when `close` is false) wrapped at kUpgradeLineWidth, continuation
// lines aligned after the tag name.
std::string element_text(const std::string& indent, const std::string& tag,
                         const std::vector<std::pair<std::string, std::string>>& attributes, bool close) {
  std::string out = indent + "<" + tag, line = out;
  const std::string continuation(indent.size() + tag.size() + 2, ' ');
  for (std::size_t k = 0; k < attributes.size(); ++k) {
    const std::string item = attributes[k].first + "=\"" + xml_escaped(attributes[k].second) + "\"";
    const std::size_t tail = k + 1 == attributes.size() ? (close ? 2 : 1) : 0;
    if (line.size() + 1 + item.size() + tail > kUpgradeLineWidth && line.size() > continuation.size()) {
      out += "\n" + continuation + item;
      line = continuation + item;
    } else {
      out += " " + item;
      line += " " + item;
    }
  }
  return out + (close ? "/>" : ">");
}

// One piece of the new tool list.
struct ListItem {
  std::string tag;  // section | stabilizer
  std::vector<std::pair<std::string, std::string>> attributes;
};

struct NumberedStabilizer {
  double position = 0;
  std::string text;
};

std::string end_condition_word(const xml::ComponentSpec& c, const std::string& name, const std::string& who) {
  const auto it = c.parameters.find(name);
  if (it == c.parameters.end()) return "pinned";
  const auto v = plain_number(it->second.value);
  if (!v || (*v != 0.0 && *v != 1.0 && *v != 2.0))
    throw ModelError(it->second.where, who + name + " = '" + it->second.value +
                                           "' is not 0, 1 or 2 written as a number: Bha's end condition is a word "
                                           "(pinned, fixed, free) and cannot follow a parameter; write the number, "
                                           "then upgrade");
  return *v == 0.0 ? "pinned" : *v == 1.0 ? "fixed" : "free";
}

// Rounded up to four significant digits, so that an interval of a whole number of such elements keeps
// that number (Bha: ceil(length / element_length - 1e-9)).
double rounded_up_length(double h) {
  const double scale = std::pow(10.0, std::floor(std::log10(h)) - 3);
  return std::ceil(h / scale - 1e-9) * scale;
}

struct UpgradePlan {
  std::string text;  // the new element
  UpgradedBha report;
  std::vector<double> stabilizers;  // positions from the bit [m], the new layout is checked against them
};

UpgradePlan plan_upgrade(const xml::ComponentSpec& c, const tinyxml2::XMLElement& e, const std::string& indent,
                         const std::map<std::string, double>& params, const components::MultiSpanBha& old) {
  const std::string who = "component '" + c.id + "': cannot upgrade to Bha: ";
  const auto text_of = [&](const std::string& name) -> const xml::Attribute* {
    const auto it = c.parameters.find(name);
    return it == c.parameters.end() ? nullptr : &it->second;
  };
  const auto value_of = [&](const xml::Attribute& a) { return xml::evaluate_quantity(a.value, params, "m"); };
  if (!c.children.empty())
    throw ModelError(c.children.front().where, who + "<" + c.children.front().tag + "> has no Bha counterpart");

  // Sections in order from the bit (length 0 = unused, no gaps: checked by MultiSpanBha).
  struct NumberedSection {
    int k;
    const xml::Attribute *length, *outer, *inner;
    double value;
  };
  std::vector<NumberedSection> sections;
  for (int k = 1; k <= kUpgradeMaxNumbered; ++k) {
    const std::string p = "section" + std::to_string(k) + "_";
    const auto* length = text_of(p + "length");
    if (!length || value_of(*length) == 0.0) continue;
    sections.push_back({k, length, text_of(p + "outer_diameter"), text_of(p + "inner_diameter"), value_of(*length)});
  }
  std::vector<NumberedStabilizer> stabilizers;
  for (int k = 1; k <= kUpgradeMaxNumbered; ++k)
    if (const auto* a = text_of("stabilizer" + std::to_string(k) + "_position"); a && value_of(*a) != 0.0)
      stabilizers.push_back({value_of(*a), a->value});
  std::stable_sort(stabilizers.begin(), stabilizers.end(),
                   [](const NumberedStabilizer& a, const NumberedStabilizer& b) { return a.position < b.position; });
  double total = 0;
  for (const auto& s : sections) total += s.value;
  const double tol = 1e-9 * total;

  // The list: each section, split where a stabilizer lies inside it; stabilizers named stabilizer<k> from
  // the bit, as MultiSpanBha's reaction rows were.
  std::vector<ListItem> items;
  std::vector<std::string> names;
  const auto* E = text_of("youngs_modulus");
  const auto* rho = text_of("density");
  std::size_t next_stabilizer = 0;
  DistanceSum bottom;  // of the current section
  double bottom_value = 0;
  const auto add_stabilizer = [&]() {
    const std::string name = "stabilizer" + std::to_string(next_stabilizer + 1);
    items.push_back({"stabilizer", {{"name", name}}});
    names.push_back(name);
    ++next_stabilizer;
  };
  for (const auto& s : sections) {
    const DistanceSum top = distance_sum(bottom, distance_of(s.length->value), 1.0);
    const double top_value = bottom_value + s.value;
    DistanceSum start = bottom;
    int piece = 0;
    const auto add_piece = [&](const std::string& length) {
      ++piece;
      const std::string name = "section" + std::to_string(s.k) + (piece > 1 ? "_" + std::to_string(piece) : "");
      std::vector<std::pair<std::string, std::string>> a{{"name", name}, {"length", length}};
      if (s.outer) a.push_back({"outer_diameter", s.outer->value});
      if (s.inner) a.push_back({"inner_diameter", s.inner->value});
      if (E) a.push_back({"youngs_modulus", E->value});
      if (rho) a.push_back({"density", rho->value});
      items.push_back({"section", std::move(a)});
      names.push_back(name);
    };
    while (next_stabilizer < stabilizers.size() && stabilizers[next_stabilizer].position < top_value - tol) {
      const DistanceSum at = distance_of(stabilizers[next_stabilizer].text);
      add_piece(distance_text(distance_sum(at, start, -1.0)));
      add_stabilizer();
      start = at;
    }
    add_piece(piece == 0 ? s.length->value : distance_text(distance_sum(top, start, -1.0)));
    while (next_stabilizer < stabilizers.size() && std::fabs(stabilizers[next_stabilizer].position - top_value) <= tol)
      add_stabilizer();
    bottom = top;
    bottom_value = top_value;
  }
  if (next_stabilizer != stabilizers.size()) throw ModelError(c.where, who + "a stabilizer lies outside the sections");
  for (const auto& p : c.points)
    if (std::find(names.begin(), names.end(), p.name) != names.end())
      throw ModelError(p.where, who + "point '" + p.name + "' would share its name with a Bha item ('" + p.name +
                                    "'); rename the point (and its connections), then upgrade");

  // The old mesh's mean element length becomes the target: about as many elements as before, spread
  // evenly, so no element is longer than the old mesh's longest.
  const auto& nodes = old.beam().nodes();
  const double h = rounded_up_length((nodes.back() - nodes.front()) / static_cast<double>(nodes.size() - 1));

  // Attributes: the old ones in their order with the numbered ones taken out (elements_per_span becomes
  // element_length), then the old defaults where Bha's differ.
  static const std::vector<std::string> mapped = {"youngs_modulus", "density", "bit_condition", "top_condition"};
  const auto* bha_info = components::find_component("Bha");
  const auto* old_info = components::find_component("MultiSpanBha");
  const auto bha_parameter = [&](const std::string& name) -> const components::ParameterInfo* {
    for (const auto& p : bha_info->parameters)
      if (p.name == name) return &p;
    return nullptr;
  };
  const auto numbered = [](const std::string& name) {
    return name.rfind("section", 0) == 0 || name.rfind("stabilizer", 0) == 0;
  };
  std::vector<std::pair<std::string, std::string>> attributes;
  for (const auto* a = e.FirstAttribute(); a; a = a->Next()) {
    const std::string name = a->Name();
    if (name == "type") {
      attributes.push_back({"type", "Bha"});
    } else if (name == "elements_per_span") {
      attributes.push_back({"element_length", number_text(h)});
    } else if (name == "id" || numbered(name) || std::find(mapped.begin(), mapped.end(), name) != mapped.end()) {
      if (name == "id") attributes.push_back({"id", a->Value()});
    } else if (!bha_parameter(name)) {
      throw ModelError({c.where.file, a->GetLineNum()}, who + "'" + name + "' has no Bha counterpart");
    } else {
      attributes.push_back({name, a->Value()});
    }
  }
  if (!text_of("elements_per_span")) attributes.push_back({"element_length", number_text(h)});
  for (const auto& p : old_info->parameters) {
    if (text_of(p.name) || numbered(p.name) || p.name == "elements_per_span" ||
        std::find(mapped.begin(), mapped.end(), p.name) != mapped.end())
      continue;
    const auto* b = bha_parameter(p.name);
    if (b && p.default_value && b->default_value != p.default_value)
      attributes.push_back({p.name, number_text(*p.default_value)});
  }

  UpgradePlan plan;
  const std::string child = indent + "  ";
  // The old element's bytes start at its '<': the first line's indent is already in the file.
  plan.text = element_text(indent, "component", attributes, false).substr(indent.size()) + "\n";
  plan.text += child + "<bit condition=\"" + end_condition_word(c, "bit_condition", who) + "\"/>\n";
  for (const auto& item : items) plan.text += element_text(child, item.tag, item.attributes, true) + "\n";
  plan.text += child + "<top condition=\"" + end_condition_word(c, "top_condition", who) + "\"/>\n";
  for (const auto& p : c.points)
    plan.text += element_text(child, "point", {{"name", p.name}, {"x", p.x.value}}, true) + "\n";
  plan.text += indent + "</component>";
  plan.report.id = c.id;
  plan.report.line = c.where.line;
  plan.report.modes = old.modes();
  plan.report.element_length = h;
  plan.report.elements_before = nodes.size() - 1;
  for (const auto& s : stabilizers) plan.stabilizers.push_back(s.position);
  return plan;
}

// Builds each upgraded BHA from the new text next to the old one, for the file's parameters and each
// case: the new layout must put the stabilizers where they were, and the kept modes are compared.
void compare_upgrade(const xml::ModelSpec& old_spec, const xml::ModelSpec& new_spec, UpgradePlan& plan) {
  std::vector<std::pair<std::string, std::map<std::string, double>>> runs{{"", {}}};
  for (const auto& c : old_spec.cases) runs.push_back({c.name, xml::case_overrides(old_spec, c, {})});
  auto& r = plan.report;
  for (const auto& [case_name, overrides] : runs) {
    const auto before = xml::build_component(old_spec, r.id, overrides);
    std::unique_ptr<components::Component> after;
    try {
      after = xml::build_component(new_spec, r.id, overrides);
    } catch (const ModelError& e) {
      throw ModelError({old_spec.file, r.line}, "component '" + r.id + "': the upgraded Bha does not build" +
                                                    (case_name.empty() ? "" : " in case '" + case_name + "'") + ": " +
                                                    e.what());
    }
    const auto& old = dynamic_cast<const components::MultiSpanBha&>(*before);
    const auto& bha = dynamic_cast<const components::Bha&>(*after);
    if (case_name.empty()) {
      r.elements_after = bha.beam().nodes().size() - 1;
      const auto& st = bha.layout().stabilizers;
      bool same = st.size() == plan.stabilizers.size();
      for (std::size_t k = 0; same && k < st.size(); ++k)
        same = std::fabs(st[k].position - plan.stabilizers[k]) <= 1e-9 * std::max(1.0, bha.layout().length());
      if (!same)
        throw ModelError({old_spec.file, r.line},
                         "component '" + r.id + "': the upgraded Bha puts its stabilizers elsewhere (internal error)");
    }
    for (std::size_t n = 1; n <= old.modes() && n <= bha.modes(); ++n) {
      const double d = std::fabs(bha.frequency(n) - old.frequency(n)) / std::max(std::fabs(old.frequency(n)), 1e-300);
      if (d > r.largest_difference || r.worst_mode == 0) {
        r.largest_difference = d;
        r.worst_mode = n;
        r.worst_case = case_name;
      }
    }
  }
}

}  // namespace

ModelUpgrade upgrade_model(const std::string& text, const std::string& path) {
  const xml::ModelSpec spec = xml::parse_string(text, path);
  tinyxml2::XMLDocument doc;
  doc.Parse(text.c_str(), text.size());  // parse_string succeeded on the same text
  std::vector<const tinyxml2::XMLElement*> elements;
  collect_components(doc.FirstChildElement(), elements);
  const auto spans = component_spans(text);
  bool located = spans.size() == elements.size();
  for (std::size_t k = 0; located && k < spans.size(); ++k)
    located = spans[k].end != std::string::npos && spans[k].line == elements[k]->GetLineNum();
  if (!located)
    throw ModelError({path, 0}, "cannot locate the <component> elements in the text (unusual markup); upgrade by hand");

  ModelUpgrade out;
  const auto params = xml::parameter_values(spec, {});
  std::vector<std::pair<std::size_t, UpgradePlan>> plans;  // (span index, plan)
  for (std::size_t k = 0; k < elements.size(); ++k) {
    const char* type = elements[k]->Attribute("type");
    const char* id = elements[k]->Attribute("id");
    if (!type || !id) continue;
    if (std::string(type) == "model") {
      const char* file = elements[k]->Attribute("file");
      out.notes.push_back("component '" + std::string(id) + "' includes '" + (file ? file : "") +
                          "': upgrade that file on its own");
      continue;
    }
    if (std::string(type) != "MultiSpanBha") continue;
    const auto c = std::find_if(spec.components.begin(), spec.components.end(),
                                [&](const xml::ComponentSpec& s) { return s.id == id; });
    if (c == spec.components.end())
      throw ModelError({path, spans[k].line},
                       "component '" + std::string(id) + "' is not a top-level component; upgrade by hand");
    const auto old_component = xml::build_component(spec, c->id);
    const auto& old = dynamic_cast<const components::MultiSpanBha&>(*old_component);
    const std::size_t line_start =
        text.rfind('\n', spans[k].begin) == std::string::npos ? 0 : text.rfind('\n', spans[k].begin) + 1;
    std::string indent = text.substr(line_start, spans[k].begin - line_start);
    if (indent.find_first_not_of(" \t") != std::string::npos) indent.assign(indent.size(), ' ');
    plans.push_back({k, plan_upgrade(*c, *elements[k], indent, params, old)});
    if (const auto eps = c->parameters.find("elements_per_span");
        eps != c->parameters.end() && !plain_number(eps->second.value))
      out.notes.push_back("component '" + c->id + "': elements_per_span = '" + eps->second.value +
                          "' follows a parameter; element_length is its value at the file's parameters (" +
                          number_text(plans.back().second.report.element_length) +
                          " m): write an expression there to keep sweeping the mesh");
  }
  out.text = text;
  for (auto it = plans.rbegin(); it != plans.rend(); ++it) {
    const auto& span = spans[it->first];
    out.text.replace(span.begin, span.end - span.begin, it->second.text);
  }
  if (plans.empty()) return out;
  const xml::ModelSpec upgraded = xml::parse_string(out.text, path);
  for (auto& [k, plan] : plans) {
    compare_upgrade(spec, upgraded, plan);
    out.upgraded.push_back(plan.report);
  }
  return out;
}

void add_upgrade_command(CLI::App& app, int& /*exit_code*/) {
  struct UpgradeArgs {
    std::string model, output;
  };
  auto a = std::make_shared<UpgradeArgs>();
  auto* cmd = app.add_subcommand(
      "upgrade", "Rewrite the legacy MultiSpanBha elements of a model as Bha tool lists (the rest as it is)");
  cmd->add_option("model", a->model, "Model file (XML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", a->output,
                  "Write the upgraded model to FILE (default: standard output); FILE may be MODEL itself");
  cmd->callback([a] {
    std::ifstream in(a->model, std::ios::binary);
    if (!in) throw ModelError({a->model, 0}, "cannot open file");
    std::stringstream ss;
    ss << in.rdbuf();
    const ModelUpgrade up = upgrade_model(ss.str(), a->model);
    std::ostream& report = a->output.empty() ? std::cerr : std::cout;
    if (up.upgraded.empty()) report << "no MultiSpanBha in " << a->model << ": nothing to upgrade\n";
    for (const auto& u : up.upgraded) {
      report << "component '" << u.id << "' (line " << u.line << "): MultiSpanBha -> Bha, element_length "
             << number_text(u.element_length) << " m (" << u.elements_before << " -> " << u.elements_after
             << " elements); the " << u.modes << " kept modes agree to " << std::setprecision(2) << u.largest_difference
             << std::setprecision(6) << " (largest at mode " << u.worst_mode
             << (u.worst_case.empty() ? "" : ", case '" + u.worst_case + "'") << ")\n";
    }
    for (const auto& n : up.notes) report << "note: " << n << "\n";
    if (a->output.empty()) {
      std::cout << up.text;
    } else {
      write_file_atomic(a->output, up.text);
      std::cout << "wrote " << a->output << "\n";
    }
  });
}

}  // namespace drillbond::app
