// report.html from report.md: the subset of Markdown the reports write (headings, paragraphs,
// "- " lists, pipe tables, images on a line of their own, fenced code, and inline `code`,
// **bold**, *emphasis*, <br>) turned into one self-contained page: the images embedded as
// base64 data: URIs, a small inline stylesheet, no script and no external resource. Both pages
// come from the same text, so they never disagree.
#ifndef BIOFORAGE_APP_REPORT_HTML_H_
#define BIOFORAGE_APP_REPORT_HTML_H_

#include <string>

namespace bioforage::report {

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
