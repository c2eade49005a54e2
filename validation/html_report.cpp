#include "validation/html_report.hpp"

#include <fmt/format.h>
#include <fstream>
#include <iterator>
#include <sstream>
#include <vector>

#include "src/io/output.hpp"

namespace pumpsim {

namespace {

std::string escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '&') out += "&amp;";
    else if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else out += c;
  }
  return out;
}

// `code` and **bold** inside one line (escaped first).
std::string inline_markup(const std::string& line) {
  const std::string text = escape(line);
  std::string out;
  bool code = false, bold = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '`') {
      out += code ? "</code>" : "<code>";
      code = !code;
    } else if (!code && text.compare(i, 2, "**") == 0) {
      out += bold ? "</b>" : "<b>";
      bold = !bold;
      ++i;
    } else {
      out += text[i];
    }
  }
  if (code) out += "</code>";
  if (bold) out += "</b>";
  return out;
}

std::vector<std::string> split_cells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  for (std::size_t i = 1; i < line.size(); ++i) {
    if (line[i] == '|') {
      cells.push_back(cell);
      cell.clear();
    } else {
      cell += line[i];
    }
  }
  return cells;
}

std::string svg_of(const std::string& folder, std::string name) {
  if (const auto dot = name.rfind('.'); dot != std::string::npos) name.resize(dot);
  // Only a plot of this folder, by the safe name pumpsim gives it: never a path out of it.
  if (name.empty() || safe_file_name(name) != name)
    return fmt::format("<p><i>(plot {} not inlined: not a plot file name)</i></p>", escape(name));
  std::ifstream in(join_path(folder, name + ".svg"));
  if (!in) return fmt::format("<p><i>(plot {}.svg not drawn: gnuplot missing?)</i></p>", escape(name));
  std::string svg{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (const auto start = svg.find("<svg"); start != std::string::npos) svg.erase(0, start);  // drop the XML prolog
  return "<div class=\"plot\">" + svg + "</div>";
}

}  // namespace

std::string markdown_to_html(const std::string& markdown, const std::string& title, const std::string& folder) {
  std::string html = fmt::format(
      "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{}</title>\n<style>body{{font-family:sans-serif;"
      "max-width:1200px;margin:2em auto;line-height:1.4}}table{{border-collapse:collapse}}td,th{{border:1px solid #bbb;"
      "padding:2px 6px;text-align:right}}td:first-child{{text-align:left}}code{{background:#f3f3f3}}.plot svg{{max-width:100%;"
      "height:auto}}</style></head><body>\n",
      escape(title));
  std::istringstream in(markdown);
  std::string line;
  bool in_list = false, in_table = false, in_code = false, table_header = false;
  std::string paragraph;
  const auto close_blocks = [&] {
    if (!paragraph.empty()) {
      html += "<p>" + paragraph + "</p>\n";
      paragraph.clear();
    }
    if (in_list) html += "</ul>\n";
    if (in_table) html += "</table>\n";
    in_list = in_table = false;
  };
  while (std::getline(in, line)) {
    if (line.rfind("```", 0) == 0) {
      close_blocks();
      html += in_code ? "</pre>\n" : "<pre>";
      in_code = !in_code;
      continue;
    }
    if (in_code) {
      html += escape(line) + "\n";
      continue;
    }
    if (line.empty()) {
      close_blocks();
      continue;
    }
    if (line.rfind("![", 0) == 0) {
      close_blocks();
      // The target is the line's last "](...)": the text before it may be data (a mix id holding "](").
      const auto open = line.rfind("](");
      const auto close = open == std::string::npos ? open : line.find(')', open);
      if (open != std::string::npos && close != std::string::npos)
        html += svg_of(folder, line.substr(open + 2, close - open - 2)) + "\n";
      continue;
    }
    if (line[0] == '#') {
      close_blocks();
      std::size_t level = 0;
      while (level < line.size() && line[level] == '#') ++level;
      html += fmt::format("<h{0}>{1}</h{0}>\n", std::min<std::size_t>(level, 6), inline_markup(line.substr(level + 1)));
      continue;
    }
    if (line[0] == '|') {
      if (!in_table) {
        close_blocks();
        html += "<table>\n";
        in_table = true;
        table_header = true;
      }
      const auto cells = split_cells(line);
      if (!cells.empty() && cells[0].find("---") != std::string::npos) continue;  // the rule under the header
      html += "<tr>";
      for (const auto& c : cells) html += fmt::format(table_header ? "<th>{}</th>" : "<td>{}</td>", inline_markup(c));
      html += "</tr>\n";
      table_header = false;
      continue;
    }
    if (line.rfind("- ", 0) == 0) {
      if (!in_list) {
        close_blocks();
        html += "<ul>\n";
        in_list = true;
      }
      html += "<li>" + inline_markup(line.substr(2)) + "</li>\n";
      continue;
    }
    paragraph += (paragraph.empty() ? "" : " ") + inline_markup(line);
  }
  close_blocks();
  if (in_code) html += "</pre>\n";
  html += "</body></html>\n";
  return html;
}

}  // namespace pumpsim
