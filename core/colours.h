// Target colours: the letters of the paper's notation, display RGB and the hue agents segment.
#ifndef BIOFORAGE_COLOURS_H_
#define BIOFORAGE_COLOURS_H_

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/proto/config.pb.h"

namespace bioforage {

constexpr int kNumColours = 6;  // BLUE .. ORANGE; config::Colour values 1 .. 6

struct ColourInfo {
  config::Colour colour;
  char letter;                 // B, Y, R, V, G, O
  const char* name;            // "blue"
  std::array<uint8_t, 3> rgb;  // as rendered on the floor
  double hue_deg;              // HSV hue of rgb, 0 .. 360
};

// Info for a valid colour (1 .. kNumColours); throws std::invalid_argument otherwise.
const ColourInfo& Info(config::Colour colour);
const ColourInfo& Info(int colour);
char Letter(int colour);
// The colour named by a letter (case-insensitive), or COLOUR_UNSPECIFIED.
config::Colour ColourFromLetter(char letter);
// "B-Y-R-V" -> {BLUE, YELLOW, RED, VIOLET}; throws std::invalid_argument naming the bad part.
std::vector<config::Colour> ParseSequence(const std::string& text);

// Colours the floor, walls and robots are rendered with (no target hue is near them).
constexpr std::array<uint8_t, 3> kFloorRgb = {96, 96, 96};
constexpr std::array<uint8_t, 3> kWallRgb = {200, 200, 200};
constexpr std::array<uint8_t, 3> kRobotRgb = {30, 30, 30};
constexpr std::array<uint8_t, 3> kSkyRgb = {150, 150, 150};

}  // namespace bioforage

#endif  // BIOFORAGE_COLOURS_H_
