#include "app/report/html.h"

#include <cctype>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string_view>
#include <vector>

#include "core/util/atomic_file.h"

namespace bioforage::report {
namespace {

namespace fs = std::filesystem;

constexpr const char* kStyle =
    "body{font-family:-apple-system,'Segoe UI',Helvetica,Arial,sans-serif;max-width:1100px;"
    "margin:2em auto;padding:0 1em;color:#222;line-height:1.45}"
    "h1,h2,h3{line-height:1.2}h2{border-bottom:1px solid #ddd;padding-bottom:.2em}"
    "table{border-collapse:collapse;margin:1em 0;font-size:.92em}"
    "th,td{border:1px solid #ccc;padding:.3em .6em;text-align:left;vertical-align:top}"
    "th{background:#f2f2f2}tr:nth-child(even) td{background:#fafafa}"
    "code{background:#f4f4f4;padding:0 .2em;border-radius:3px}"
    "pre{background:#f4f4f4;padding:.8em;overflow-x:auto}"
    "figure{margin:1.5em 0}img{max-width:100%;height:auto;border:1px solid #eee}"
    "figcaption{color:#555;font-size:.9em}.missing{color:#a00}";

std::string Escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// Replaces each pair of `mark` in (escaped) text by <tag>...</tag>.
std::string Pairs(const std::string& s, const std::string& mark, const std::string& tag) {
  std::string out;
  size_t pos = 0;
  while (true) {
    const size_t a = s.find(mark, pos);
    const size_t b = a == std::string::npos ? a : s.find(mark, a + mark.size());
    if (b == std::string::npos || b == a + mark.size()) break;
    out += s.substr(pos, a - pos) + "<" + tag + ">" +
           s.substr(a + mark.size(), b - a - mark.size()) + "</" + tag + ">";
    pos = b + mark.size();
  }
  return out + s.substr(pos);
}

bool IsColourLetter(char c) { return std::string_view("BYRVGO").find(c) != std::string_view::npos; }

bool IsWordChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

}  // namespace

std::string PaperNotation(const std::string& s) {
  std::string out;
  size_t pos = 0;
  for (size_t r; (r = s.find("R_", pos)) != std::string::npos;) {
    size_t end = std::string::npos;  // one past the notation at r, if it is one
    std::string colours;
    if (r > 0 && IsWordChar(s[r - 1])) {
      // part of a longer word (FOO_R_B): not the notation
    } else if (r + 2 < s.size() && IsColourLetter(s[r + 2]) &&
               (r + 3 == s.size() || !IsWordChar(s[r + 3]))) {
      colours = s.substr(r + 2, 1);
      end = r + 3;
    } else if (r + 2 < s.size() && s[r + 2] == '{') {
      const size_t close = s.find('}', r + 3);
      const std::string inner = close == std::string::npos ? "" : s.substr(r + 3, close - r - 3);
      bool ok = !inner.empty();
      for (size_t i = 0; i < inner.size() && ok; ++i) {
        ok = i % 2 == 0 ? IsColourLetter(inner[i]) : inner[i] == ',';
      }
      if (ok && inner.size() % 2 == 1) {
        colours = inner;
        end = close + 1;
      }
    }
    if (end == std::string::npos) {
      out += s.substr(pos, r + 2 - pos);
      pos = r + 2;
      continue;
    }
    out += s.substr(pos, r - pos) + "R<sub>" + colours + "</sub>";
    pos = end;
  }
  return out + s.substr(pos);
}

namespace {

// Inline Markdown: `code` (verbatim), **bold**, *emphasis*, <br>, \| and \*; the paper's
// notation R_{B,V} as R<sub>B,V</sub>, in code spans too (PaperNotation).
std::string Inline(const std::string& s) {
  std::string out;
  size_t pos = 0;
  while (pos < s.size()) {
    const size_t a = s.find('`', pos);
    const size_t b = a == std::string::npos ? a : s.find('`', a + 1);
    std::string text = s.substr(pos, b == std::string::npos ? std::string::npos : a - pos);
    std::string escaped = Escape(text);
    for (size_t i; (i = escaped.find("&lt;br&gt;")) != std::string::npos;) {
      escaped.replace(i, 10, "<br>");
    }
    for (size_t i; (i = escaped.find("\\|")) != std::string::npos;) escaped.replace(i, 2, "|");
    for (size_t i; (i = escaped.find("\\*")) != std::string::npos;) escaped.replace(i, 2, "&#42;");
    out += PaperNotation(Pairs(Pairs(escaped, "**", "strong"), "*", "em"));
    if (b == std::string::npos) break;
    out += "<code>" + PaperNotation(Escape(s.substr(a + 1, b - a - 1))) + "</code>";
    pos = b + 1;
  }
  return out;
}

// The cells of a pipe-table row, split at unescaped '|' outside code spans.
std::vector<std::string> Cells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  bool code = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (c == '\\' && i + 1 < line.size() && line[i + 1] == '|') {
      cell += "\\|";
      ++i;
    } else if (c == '|' && !code) {
      cells.push_back(cell);
      cell.clear();
    } else {
      if (c == '`') code = !code;
      cell += c;
    }
  }
  cells.push_back(cell);
  // The text before the first and after the last '|' is not a cell.
  if (!cells.empty()) cells.erase(cells.begin());
  if (!cells.empty() && cells.back().find_first_not_of(' ') == std::string::npos) cells.pop_back();
  for (std::string& c : cells) {
    const size_t b = c.find_first_not_of(' '), e = c.find_last_not_of(' ');
    c = b == std::string::npos ? "" : c.substr(b, e - b + 1);
  }
  return cells;
}

bool IsSeparator(const std::string& line) {
  if (line.empty() || line[0] != '|') return false;
  return line.find_first_not_of("|-: ") == std::string::npos;
}

std::string Table(const std::vector<std::string>& lines) {
  std::string out = "<table>\n";
  size_t first = 0;
  if (lines.size() >= 2 && IsSeparator(lines[1])) {
    out += "<thead><tr>";
    for (const std::string& c : Cells(lines[0])) out += "<th>" + Inline(c) + "</th>";
    out += "</tr></thead>\n";
    first = 2;
  }
  out += "<tbody>\n";
  for (size_t i = first; i < lines.size(); ++i) {
    out += "<tr>";
    for (const std::string& c : Cells(lines[i])) out += "<td>" + Inline(c) + "</td>";
    out += "</tr>\n";
  }
  return out + "</tbody>\n</table>\n";
}

std::string ReadBinary(const fs::path& path, bool* ok) {
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  *ok = in.good() || in.eof();
  *ok = *ok && !bytes.empty();
  return bytes;
}

std::string Mime(const std::string& file) {
  const std::string ext = fs::path(file).extension().string();
  if (ext == ".jpg" || ext == ".jpeg") return "image/jpeg";
  if (ext == ".svg") return "image/svg+xml";
  return "image/png";
}

// ![caption](file) alone on a line: a figure with the file embedded.
bool Image(const std::string& line, const std::string& image_dir, std::string* html) {
  if (line.rfind("![", 0) != 0 || line.back() != ')') return false;
  const size_t mid = line.find("](");
  if (mid == std::string::npos) return false;
  const std::string caption = line.substr(2, mid - 2);
  const std::string file = line.substr(mid + 2, line.size() - mid - 3);
  bool ok = false;
  const std::string bytes = ReadBinary(fs::path(image_dir) / file, &ok);
  if (!ok) {
    *html = "<p class=\"missing\">" + Escape(file) + " is missing.</p>\n";
    return true;
  }
  *html = "<figure><img alt=\"" + Escape(caption) + "\" src=\"data:" + Mime(file) + ";base64," +
          Base64(bytes) + "\"><figcaption>" + Inline(caption) + "</figcaption></figure>\n";
  return true;
}

int HeadingLevel(const std::string& line) {
  size_t n = 0;
  while (n < line.size() && line[n] == '#') ++n;
  return n >= 1 && n <= 6 && n < line.size() && line[n] == ' ' ? static_cast<int>(n) : 0;
}

}  // namespace

std::string Base64(const std::string& bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const size_t n = std::min<size_t>(3, bytes.size() - i);
    uint32_t v = 0;
    for (size_t j = 0; j < 3; ++j) {
      v = (v << 8) | (j < n ? static_cast<unsigned char>(bytes[i + j]) : 0u);
    }
    for (size_t j = 0; j < 4; ++j) {
      out += j <= n ? kAlphabet[(v >> (18 - 6 * j)) & 63] : '=';
    }
  }
  return out;
}

std::string MarkdownToHtml(const std::string& markdown, const std::string& title,
                           const std::string& image_dir) {
  std::vector<std::string> lines;
  std::istringstream in(markdown);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  std::string body;
  std::string paragraph;
  auto flush = [&] {
    if (!paragraph.empty()) body += "<p>" + Inline(paragraph) + "</p>\n";
    paragraph.clear();
  };
  for (size_t i = 0; i < lines.size(); ++i) {
    const std::string& line = lines[i];
    std::string html;
    if (line.rfind("```", 0) == 0) {
      flush();
      body += "<pre>";
      for (++i; i < lines.size() && lines[i].rfind("```", 0) != 0; ++i) {
        body += Escape(lines[i]) + "\n";
      }
      body += "</pre>\n";
    } else if (const int h = HeadingLevel(line); h > 0) {
      flush();
      const std::string n = std::to_string(h);
      body += "<h" + n + ">" + Inline(line.substr(h + 1)) + "</h" + n + ">\n";
    } else if (!line.empty() && line[0] == '|') {
      flush();
      std::vector<std::string> rows;
      for (; i < lines.size() && !lines[i].empty() && lines[i][0] == '|'; ++i) {
        rows.push_back(lines[i]);
      }
      --i;
      body += Table(rows);
    } else if (line.rfind("- ", 0) == 0) {
      flush();
      body += "<ul>\n";
      for (; i < lines.size() && lines[i].rfind("- ", 0) == 0; ++i) {
        body += "<li>" + Inline(lines[i].substr(2)) + "</li>\n";
      }
      --i;
      body += "</ul>\n";
    } else if (Image(line, image_dir, &html)) {
      flush();
      body += html;
    } else if (line.find_first_not_of(' ') == std::string::npos) {
      flush();
    } else {
      paragraph += (paragraph.empty() ? "" : " ") + line;
    }
  }
  flush();
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
         "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>" +
         Escape(title) + "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n" + body +
         "</body>\n</html>\n";
}

std::string WriteHtmlReport(const std::string& markdown, const std::string& title,
                            const std::string& dir) {
  const std::string path = (fs::path(dir) / "report.html").string();
  WriteFileAtomically(path, MarkdownToHtml(markdown, title, dir));
  return path;
}

}  // namespace bioforage::report
