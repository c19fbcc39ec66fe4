#include "core/colours.h"

#include <cctype>
#include <stdexcept>

namespace bioforage {
namespace {

const std::array<ColourInfo, kNumColours> kColours = {{
    {config::BLUE, 'B', "blue", {30, 60, 255}, 228.0},
    {config::YELLOW, 'Y', "yellow", {255, 230, 0}, 54.0},
    {config::RED, 'R', "red", {230, 20, 20}, 0.0},
    {config::VIOLET, 'V', "violet", {170, 40, 230}, 282.0},
    {config::GREEN, 'G', "green", {20, 200, 40}, 126.0},
    {config::ORANGE, 'O', "orange", {255, 130, 0}, 30.6},
}};

}  // namespace

const ColourInfo& Info(int colour) {
  if (colour < 1 || colour > kNumColours) {
    throw std::invalid_argument("not a target colour: " + std::to_string(colour));
  }
  return kColours[colour - 1];
}

const ColourInfo& Info(config::Colour colour) { return Info(static_cast<int>(colour)); }

char Letter(int colour) { return Info(colour).letter; }

config::Colour ColourFromLetter(char letter) {
  const char up = static_cast<char>(std::toupper(static_cast<unsigned char>(letter)));
  for (const ColourInfo& c : kColours) {
    if (c.letter == up) return c.colour;
  }
  return config::COLOUR_UNSPECIFIED;
}

std::vector<config::Colour> ParseSequence(const std::string& text) {
  // Letters separated by '-' or ','; spaces are ignored.
  std::vector<config::Colour> out;
  std::string part;
  auto flush = [&]() {
    if (part.size() != 1 || ColourFromLetter(part[0]) == config::COLOUR_UNSPECIFIED) {
      throw std::invalid_argument("'" + part + "' in sequence \"" + text +
                                  "\" is not a colour letter (B, Y, R, V, G, O)");
    }
    out.push_back(ColourFromLetter(part[0]));
    part.clear();
  };
  for (char ch : text) {
    if (ch == ' ' || ch == '\t') continue;
    if (ch == '-' || ch == ',') {
      flush();
    } else {
      part.push_back(ch);
    }
  }
  flush();
  return out;
}

}  // namespace bioforage
