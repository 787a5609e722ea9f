// DIR/line_report.html (campaigns/run/line.hpp): the line's outcome, utilisation against chainage and the
// table of bridges linking each one's report. Plain HTML with the figure as an SVG drawn here, in the page:
// it needs no plotting library and stands alone (no request outside file: and data:).
#include <algorithm>
#include <cstdio>

#include "campaigns/run/line.hpp"
#include "input/json_input.hpp"
#include "input/output_safety.hpp"

namespace viaduct::campaigns {

namespace {

using json = nlohmann::json;

std::string html_escape(const std::string& text) {
  std::string out;
  for (char ch : printable(text)) {
    if (ch == '&') out += "&amp;";
    else if (ch == '<') out += "&lt;";
    else if (ch == '>') out += "&gt;";
    else if (ch == '"') out += "&quot;";
    else out += ch;
  }
  return out;
}

std::string base64(const std::string& in) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(in[i]) << 16) | (static_cast<unsigned char>(in[i + 1]) << 8) |
                       static_cast<unsigned char>(in[i + 2]);
    for (int k = 18; k >= 0; k -= 6) out += t[(v >> k) & 63];
  }
  if (i + 1 == in.size()) {
    const unsigned v = static_cast<unsigned char>(in[i]) << 16;
    out += std::string{t[(v >> 18) & 63], t[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == in.size()) {
    const unsigned v = (static_cast<unsigned char>(in[i]) << 16) | (static_cast<unsigned char>(in[i + 1]) << 8);
    out += std::string{t[(v >> 18) & 63], t[(v >> 12) & 63], t[(v >> 6) & 63], '='};
  }
  return out;
}

// Utilisation of each bridge's governing check against chainage, the limit at 1 (an SVG, drawn here: the
// line's page needs no plotting library).
std::string utilisation_svg(const json& summary) {
  const double W = 760, H = 300, left = 60, right = 20, top = 20, bottom = 45;
  double x0 = 0, x1 = 1, y1 = 1.2;
  bool first = true;
  for (const json& r : summary["bridges"]) {
    const double x = r["chainage_km"].get<double>();
    x0 = first ? x : std::min(x0, x);
    x1 = first ? x : std::max(x1, x);
    first = false;
    if (r["utilisation"].is_number()) y1 = std::max(y1, 1.1 * r["utilisation"].get<double>());
  }
  if (x1 - x0 < 1e-9) {
    x0 -= 0.5;
    x1 += 0.5;
  }
  const double pad = 0.03 * (x1 - x0);
  x0 -= pad;
  x1 += pad;
  const auto X = [&](double x) { return left + (x - x0) / (x1 - x0) * (W - left - right); };
  const auto Y = [&](double y) { return H - bottom - y / y1 * (H - top - bottom); };
  char buf[512];
  std::string s =
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"760\" height=\"300\" font-family=\"sans-serif\" "
      "font-size=\"11\"><rect width=\"760\" height=\"300\" fill=\"white\"/>";
  std::snprintf(buf, sizeof buf, "<line x1=\"%g\" y1=\"%g\" x2=\"%g\" y2=\"%g\" stroke=\"black\"/>", left, H - bottom, W - right,
                H - bottom);
  s += buf;
  std::snprintf(buf, sizeof buf, "<line x1=\"%g\" y1=\"%g\" x2=\"%g\" y2=\"%g\" stroke=\"black\"/>", left, top, left, H - bottom);
  s += buf;
  for (int k = 0; k <= 5; ++k) {
    const double y = y1 * k / 5.0, x = x0 + (x1 - x0) * k / 5.0;
    std::snprintf(buf, sizeof buf, "<text x=\"%g\" y=\"%g\" text-anchor=\"end\">%.2f</text>", left - 4, Y(y) + 4, y);
    s += buf;
    std::snprintf(buf, sizeof buf, "<text x=\"%g\" y=\"%g\" text-anchor=\"middle\">%.1f</text>", X(x), H - bottom + 15, x);
    s += buf;
  }
  std::snprintf(buf, sizeof buf,
                "<line x1=\"%g\" y1=\"%g\" x2=\"%g\" y2=\"%g\" stroke=\"#c00\" stroke-dasharray=\"6 4\"/>"
                "<text x=\"%g\" y=\"%g\" fill=\"#c00\" text-anchor=\"end\">limit</text>",
                left, Y(1.0), W - right, Y(1.0), W - right, Y(1.0) - 4);
  s += buf;
  std::snprintf(buf, sizeof buf,
                "<text x=\"%g\" y=\"%g\" text-anchor=\"middle\">chainage (km)</text><text x=\"14\" y=\"%g\" "
                "text-anchor=\"middle\" transform=\"rotate(-90 14 %g)\">utilisation of the governing check</text>",
                (left + W - right) / 2, H - 8, (top + H - bottom) / 2, (top + H - bottom) / 2);
  s += buf;
  for (const json& r : summary["bridges"]) {
    if (!r["utilisation"].is_number()) continue;
    const std::string o = r["outcome"].get<std::string>();
    const char* colour = o == "pass" ? "#2a7" : o == "fail" ? "#c00" : "#e90";
    std::snprintf(buf, sizeof buf, "<circle cx=\"%g\" cy=\"%g\" r=\"4\" fill=\"%s\"/>", X(r["chainage_km"].get<double>()),
                  Y(r["utilisation"].get<double>()), colour);
    s += buf;
  }
  return s + "</svg>";
}

}  // namespace

std::string line_report_html(const json& summary) {
  const std::string name = summary.value("name", std::string());
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>Line report: " + html_escape(name) +
                  "</title><style>body{font-family:sans-serif;margin:2em;max-width:60em}table{border-collapse:collapse}"
                  "td,th{border:1px solid #999;padding:2px 6px;text-align:left}td.num{text-align:right}"
                  ".fail{color:#c00}.pass{color:#2a7}.other{color:#b60}"
                  // Each section on a page of its own in print, as the compliance report (reports/html.cpp).
                  "@media print{h2{page-break-before:always}tr{break-inside:avoid}}</style></head><body>\n";
  const std::string outcome = summary["outcome"].get<std::string>();
  const std::string cls = outcome == "pass" ? "pass" : outcome == "fail" ? "fail" : "other";
  h += "<h1>Line report: " + html_escape(name) + "</h1>\n<p>Line outcome: <strong class=\"" + cls + "\">" + html_escape(outcome) +
       "</strong> — " + std::to_string(summary["n_pass"].get<int>()) + " of " +
       std::to_string(summary["n_bridges"].get<std::size_t>()) +
       " bridges pass. The rule: " + html_escape(summary["rule"].get<std::string>()) +
       ". Each bridge's verdicts, their clauses, limits and sources are in its own report (linked below).</p>\n";
  h += "<h2>Utilisation against chainage</h2>\n<figure id=\"utilisation\"><img alt=\"utilisation of each bridge's governing "
       "check against chainage\" src=\"data:image/svg+xml;base64," +
       base64(utilisation_svg(summary)) +
       "\"><figcaption>The governing check's utilisation (value / limit) of each bridge against its chainage; red: the "
       "bridge fails, green: passes, orange: not passed otherwise (incomplete, unresolved, its run "
       "failed).</figcaption></figure>\n";
  h += "<h2>Bridges</h2>\n<table><tr><th>bridge</th><th>chainage (km)</th><th>outcome</th><th>governing check</th>"
       "<th>utilisation</th><th>value</th><th>limit</th><th>train</th><th>speed (km/h)</th><th>report</th></tr>\n";
  const auto num = [](const json& v, int digits) {
    return v.is_number() ? format_number(v.get<double>(), digits) : std::string();
  };
  for (const json& r : summary["bridges"]) {
    const std::string o = r["outcome"].get<std::string>();
    const std::string folder = r["folder"].get<std::string>();
    h += "<tr><td>" + html_escape(r["name"].get<std::string>()) + "</td><td class=\"num\">" + num(r["chainage_km"], 10) +
         "</td><td class=\"" +
         (o == "pass"   ? "pass"
          : o == "fail" ? "fail"
                        : "other") +
         "\">" + html_escape(o) + "</td><td>" +
         (r["governing_check"].is_string() ? html_escape(r["governing_check"].get<std::string>()) : "") +
         "</td><td class=\"num\">" + num(r["utilisation"], 3) + "</td><td class=\"num\">" + num(r["value"], 4) + " " +
         (r["unit"].is_string() ? html_escape(r["unit"].get<std::string>()) : "") + "</td><td class=\"num\">" +
         num(r["limit"], 4) + "</td><td>" + (r["train"].is_string() ? html_escape(r["train"].get<std::string>()) : "") +
         "</td><td class=\"num\">" + num(r["speed_kmh"], 5) + "</td><td><a href=\"" + html_escape(folder) +
         "/report.html\">report</a> · <a href=\"" + html_escape(folder) + "/summary.json\">summary.json</a></td></tr>\n";
  }
  return h + "</table>\n</body></html>\n";
}

}  // namespace viaduct::campaigns
