#include "tests/util/text_mutation.h"

#include <regex>
#include <utility>
#include <vector>

namespace bioforage::testing {
namespace {

const std::vector<std::string>& ExtremeNumbers() {
  static const std::vector<std::string> v = {"0",
                                             "-0",
                                             "-1",
                                             "1e308",
                                             "-1e308",
                                             "1e-9",
                                             "nan",
                                             "inf",
                                             "-inf",
                                             "2147483648",
                                             "-2147483649",
                                             "9223372036854775808",
                                             "1e20",
                                             "0.5",
                                             "-5",
                                             "1000000",
                                             "18446744073709551616",
                                             "0x7fffffff",
                                             "3",
                                             "1e-320",
                                             "4.9e-324",
                                             "99999999999999999999999999999"};
  return v;
}

const std::vector<std::string>& Snippets() {
  static const std::vector<std::string> v = {
      "brain { vision_saturation_px: -3 }\n",
      "brain { vision_hue_tolerance_deg: nan }\n",
      "physics { control_period_s: 1e-9 }\n",
      "arena { name: \"\xff\xfe\" }\n",
      "arena { arena_class: \"bogus\" }\n",
      "robots: 200\n",
      "seed: 18446744073709551615\n",
      "target { colour: GREEN position { x: 0 y: 0 } }\n",
      "start { id: 0 position { x: 0 y: 0 } heading_deg: 1e300 }\n",
      "sequence: \"B-Y-R-V-G-O\"\n",
      "fault { name: \"x\" faults: \"explode everything now\" }\n",
      "fault { name: \"y\" kill_agent: \"9@3\" }\n",
      "fault { name: \"z\" faults: \"kill agent-random @cycle 1; restart agent-random @+1s\" }\n",
      "variant { name: \"v\" brain { i_ina: 1e308 } }\n",
      "robots: [1, 2, 3]\n",
      "cycles: 0\n",
      "{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{{\n",
      "\"\\",
  };
  return v;
}

}  // namespace

std::string MutateText(std::mt19937_64& rng, std::string text) {
  static const std::regex number(R"(-?[0-9][0-9.eE+\-]*)");
  auto pick = [&](size_t n) { return n == 0 ? size_t{0} : static_cast<size_t>(rng() % n); };
  const int edits = 1 + static_cast<int>(rng() % 3);
  for (int k = 0; k < edits; ++k) {
    const size_t at = pick(text.size() + 1);
    switch (rng() % 8) {
      case 0: {  // a number replaced by an extreme one
        std::vector<std::pair<size_t, size_t>> spans;
        for (auto it = std::sregex_iterator(text.begin(), text.end(), number);
             it != std::sregex_iterator(); ++it) {
          spans.emplace_back(it->position(), it->length());
        }
        if (spans.empty()) break;
        const auto [pos, len] = spans[pick(spans.size())];
        text.replace(pos, len, ExtremeNumbers()[pick(ExtremeNumbers().size())]);
        break;
      }
      case 1:  // a span deleted
        text.erase(at, 1 + pick(40));
        break;
      case 2: {  // random bytes, often not UTF-8
        std::string bytes(1 + pick(8), '\0');
        for (char& c : bytes) c = static_cast<char>(rng() & 0xff);
        text.insert(at, bytes);
        break;
      }
      case 3:  // truncated
        text.resize(at);
        break;
      case 4: {  // a line duplicated
        const size_t b = text.rfind('\n', at == 0 ? 0 : at - 1);
        const size_t start = b == std::string::npos ? 0 : b + 1;
        const size_t end = text.find('\n', start);
        text.insert(start, text.substr(start, end == std::string::npos ? end : end - start + 1));
        break;
      }
      case 5:  // a crafted field added
        text.insert(text.rfind('\n', at) == std::string::npos ? 0 : text.rfind('\n', at) + 1,
                    Snippets()[pick(Snippets().size())]);
        break;
      case 6:  // a character replaced by syntax
        if (!text.empty()) text[pick(text.size())] = "{}:\"[],#\n\\-."[pick(13)];
        break;
      default:  // the text's second half appended again (repeated fields, deep nesting)
        text += text.substr(text.size() / 2);
        break;
    }
  }
  return text;
}

}  // namespace bioforage::testing
