#pragma once
// Text placed in the reports' HTML: escaped, so that a name or a message cannot open a tag.
#include <string>

namespace ecpd::reports {

inline std::string escapeHtml(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

// Escaped, with a line-break opportunity (<wbr>) after each underscore: a property id such as
// coriolis_consistency in a narrow column header, so that the scenario × property matrix fits
// a 1400 px window.
inline std::string escapeHtmlBreakable(const std::string& s) {
  std::string out;
  for (char c : escapeHtml(s)) {
    out += c;
    if (c == '_') out += "<wbr>";
  }
  return out;
}

// A name as one segment of a relative URL (a link to a scenario's folder): every byte but
// the unreserved ones percent-encoded, so that no name reaches outside its folder or starts
// a query, a fragment or a scheme.
inline std::string urlSegment(const std::string& s) {
  static const char* hex = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : s) {
    if ((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' ||
        c == '_' || c == '~' || (c == '.' && s != "." && s != ".."))
      out += static_cast<char>(c);
    else
      out += {'%', hex[c >> 4], hex[c & 15]};
  }
  return out;
}

// What the panels draw of a series (plots.h, drawnSamples), in words for the page.
inline constexpr const char* kDecimationNote =
    "per pixel column the first, lowest, highest and last sample, thinned where a run is straight "
    "to 0.5 px";

// The reports' style sheet: panels scale with the page (each SVG has an explicit size and is
// drawn at the width of its grid cell); colours print; printed, each section starts a page
// after the verdicts.
inline constexpr const char* kReportStyle =
    "*{-webkit-print-color-adjust:exact;print-color-adjust:exact}\n"
    "body{font-family:sans-serif;margin:2em;color:#111}\n"
    "table{border-collapse:collapse;margin:0.4em 0}\n"
    "td,th{border:1px solid #999;padding:3px "
    "6px;font-size:13px;vertical-align:top;text-align:left}\n"
    "td.num{text-align:right;white-space:nowrap}\n"
    ".pass,tr.pass td{background:#d3f0d3} .fail,tr.fail td{background:#f5a9a9}\n"
    ".accepted,tr.accepted td{background:#fde0a8} .surprise,tr.surprise td{background:#b9d6f5}\n"
    ".baseline,tr.baseline td{background:#eee;color:#555}\n"
    "tr.claim-holds td{background:#efe} tr.claim-fails td{background:#fed}\n"
    ".banner{font-size:22px;padding:6px 14px;display:inline-block;border:2px solid;margin:0.2em "
    "0}\n"
    ".banner.held{background:#d3f0d3;border-color:#282} "
    ".banner.violated{background:#f5a9a9;border-color:#b22}\n"
    "table.matrix td{text-align:center;font-size:12px} table.matrix "
    "td:first-child{text-align:left}\n"
    ".legend span{padding:2px 6px;margin-right:6px;font-size:12px}\n"
    ".panels{display:grid;grid-template-columns:repeat(auto-fill,minmax(560px,1fr));gap:8px}\n"
    ".panel{min-width:0} .panel svg{display:block;width:100%;height:auto}\n"
    "@page{size:A4 landscape;margin:12mm}\n"
    "@media print{body{margin:0} td,th{font-size:9px;padding:2px 3px} "
    ".panels{grid-template-columns:repeat(2,1fr)}"
    " .panel{break-inside:avoid} h2,h3{break-after:avoid} tr{break-inside:avoid}"
    " section.evidence,section.scenario,section.before-after{break-before:page} "
    "a{color:inherit}}\n";

}  // namespace ecpd::reports
