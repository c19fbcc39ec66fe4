// report.html from report.md: the subset of Markdown the reports write (headings, paragraphs,
// "- " lists, pipe tables, images on a line of their own, fenced code, and inline `code`,
// **bold**, *emphasis*, <br>) turned into one self-contained page: the images embedded as
// base64 data: URIs, a small inline stylesheet, no script and no external resource. Both pages
// come from the same text, so they never disagree.
#ifndef BIOFORAGE_APP_REPORT_HTML_H_
#define BIOFORAGE_APP_REPORT_HTML_H_

#include <string>

namespace bioforage::report {

// The paper's notation as the paper prints it: each R_X and R_{X,Y,...} (X, Y colour letters)
// in `html` becomes R<sub>X</sub>, R<sub>X,Y,...</sub>; everything else is left as it is. The
// text form stays in the terminal, JSON and CSV; only the HTML page shows the subscript.
std::string PaperNotation(const std::string& html);

// RFC 4648 base64 (with padding).
std::string Base64(const std::string& bytes);

// The page for `markdown`; an image ![caption](FILE) is read from image_dir/FILE (a missing or
// unreadable file becomes a line saying so). `title` is the page's <title>.
std::string MarkdownToHtml(const std::string& markdown, const std::string& title,
                           const std::string& image_dir);

// Writes DIR/report.html from DIR/report.md's text `markdown` (atomically); returns its path.
// Throws std::runtime_error if it cannot be written.
std::string WriteHtmlReport(const std::string& markdown, const std::string& title,
                            const std::string& dir);

}  // namespace bioforage::report

#endif  // BIOFORAGE_APP_REPORT_HTML_H_
