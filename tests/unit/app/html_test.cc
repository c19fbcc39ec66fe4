// report.html from report.md (app/report/html.h): the Markdown subset the reports write becomes
// HTML tables, headings, lists and figures with the image files embedded as base64 data: URIs.
#include "app/report/html.h"

#include <gtest/gtest.h>

#include <string>

#include "tests/util/test_util.h"

namespace bioforage::report {
namespace {

using bioforage::testing::ScratchDir;
using bioforage::testing::WriteFile;

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

TEST(Base64Test, MatchesRfc4648Vectors) {
  EXPECT_EQ(Base64(""), "");
  EXPECT_EQ(Base64("f"), "Zg==");
  EXPECT_EQ(Base64("fo"), "Zm8=");
  EXPECT_EQ(Base64("foo"), "Zm9v");
  EXPECT_EQ(Base64("foob"), "Zm9vYg==");
  EXPECT_EQ(Base64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(Base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(Base64(std::string("\xff\x00\xfe", 3)), "/wD+");
}

TEST(MarkdownToHtmlTest, TablesBecomeHtmlTablesWithHeaderAndEscapedPipes) {
  const std::string md =
      "# Title\n\nSome *text* and **bold** with `a|b` code.\n\n"
      "| Robot | B | Note |\n| --- | --- | --- |\n| R0 | 7.4 | x \\| y<br>z |\n"
      "| R1 | 22.0 | `R_{B,V} - R_Y` |\n\n## Next\n\n- one\n- two <3\n";
  const std::string html = MarkdownToHtml(md, "T & U", "/nonexistent");
  EXPECT_NE(html.find("<title>T &amp; U</title>"), std::string::npos);
  EXPECT_NE(html.find("<h1>Title</h1>"), std::string::npos);
  EXPECT_NE(html.find("<h2>Next</h2>"), std::string::npos);
  EXPECT_NE(html.find("<p>Some <em>text</em> and <strong>bold</strong> with <code>a|b</code> "
                      "code.</p>"),
            std::string::npos)
      << html;
  EXPECT_EQ(Count(html, "<table>"), 1);
  EXPECT_NE(html.find("<thead><tr><th>Robot</th><th>B</th><th>Note</th></tr></thead>"),
            std::string::npos)
      << html;
  EXPECT_NE(html.find("<tr><td>R0</td><td>7.4</td><td>x | y<br>z</td></tr>"), std::string::npos)
      << html;
  EXPECT_NE(html.find("<td><code>R<sub>B,V</sub> - R<sub>Y</sub></code></td>"), std::string::npos)
      << html;
  EXPECT_NE(html.find("<li>two &lt;3</li>"), std::string::npos) << html;
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("http"), std::string::npos) << "no external resource";
}

TEST(PaperNotationTest, ColoursBecomeASubscript) {
  EXPECT_EQ(PaperNotation("R_{B,V} - R_Y - R_R"),
            "R<sub>B,V</sub> - R<sub>Y</sub> - R<sub>R</sub>");
  EXPECT_EQ(PaperNotation("(R_{B,Y,R,V}, R_G; R_O)"),
            "(R<sub>B,Y,R,V</sub>, R<sub>G</sub>; R<sub>O</sub>)");
  EXPECT_EQ(PaperNotation("ends R_B."), "ends R<sub>B</sub>.");
}

TEST(PaperNotationTest, LeavesWhatIsNotTheNotationAlone) {
  for (const std::string s : {"", "R_", "R_X", "R_Bx", "R_{}", "R_{B,}", "R_{B V}", "R_{B,V",
                              "FOO_R_B", "XR_{B,V}", "I_ina", "run_data.json", "R_B_count"}) {
    EXPECT_EQ(PaperNotation(s), s);
  }
}

TEST(MarkdownToHtmlTest, TheSolutionIsPrintedAsInThePaper) {
  const std::string html = MarkdownToHtml(
      "## Solution R_{B,V} - R_Y\n\nFinal: **R_{B,V} - R_R**, file `run_data.json`.\n\n"
      "```\nsolution: R_{B,V} - R_Y\n```\n",
      "R_{B,V}", "/nonexistent");
  EXPECT_NE(html.find("<h2>Solution R<sub>B,V</sub> - R<sub>Y</sub></h2>"), std::string::npos)
      << html;
  EXPECT_NE(html.find("<strong>R<sub>B,V</sub> - R<sub>R</sub></strong>"), std::string::npos)
      << html;
  EXPECT_NE(html.find("<code>run_data.json</code>"), std::string::npos) << html;
  // Terminal output quoted in a fenced block, and the page title, keep the text form.
  EXPECT_NE(html.find("<pre>solution: R_{B,V} - R_Y\n</pre>"), std::string::npos) << html;
  EXPECT_NE(html.find("<title>R_{B,V}</title>"), std::string::npos) << html;
  EXPECT_EQ(html.find("R_{B,V} - R_R"), std::string::npos) << html;
}

TEST(MarkdownToHtmlTest, ImagesAreEmbeddedAndMissingOnesAreSaid) {
  ScratchDir dir("html-test");
  WriteFile(dir.path() + "/a.png", "foobar");
  const std::string html =
      MarkdownToHtml("![A *plot*](a.png)\n\n![Gone](gone.png)\n", "t", dir.path());
  EXPECT_NE(html.find("<img alt=\"A *plot*\" src=\"data:image/png;base64,Zm9vYmFy\">"),
            std::string::npos)
      << html;
  EXPECT_NE(html.find("<figcaption>A <em>plot</em></figcaption>"), std::string::npos) << html;
  EXPECT_NE(html.find("gone.png is missing"), std::string::npos) << html;
  EXPECT_EQ(Count(html, "<img"), 1);
}

TEST(MarkdownToHtmlTest, WriteHtmlReportWritesReportHtmlInTheFolder) {
  ScratchDir dir("html-test");
  const std::string path = WriteHtmlReport("# R\n", "R", dir.path());
  EXPECT_EQ(path, dir.path() + "/report.html");
  EXPECT_NE(bioforage::testing::ReadFile(path).find("<h1>R</h1>"), std::string::npos);
}

}  // namespace
}  // namespace bioforage::report
