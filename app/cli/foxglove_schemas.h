// The JSON Schemas of the messages `bioforage record --mcap` writes (app/cli/record_mcap.h): the
// Foxglove well-known schemas it uses (foxglove.SceneUpdate, foxglove.FrameTransforms,
// foxglove.RawImage, foxglove.Log), each with the fields bioforage fills, under the names
// Foxglove recognises, so its panels show them as they are; and bioforage's own plottable
// messages (bioforage.Thresholds, bioforage.Rw). Foxglove reads a RawImage's `data`, base64
// text in JSON, as bytes because its schema says so (contentEncoding base64).
#ifndef BIOFORAGE_CLI_FOXGLOVE_SCHEMAS_H_
#define BIOFORAGE_CLI_FOXGLOVE_SCHEMAS_H_

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace bioforage::cli::foxglove {

nlohmann::json SceneUpdateSchema();
nlohmann::json FrameTransformsSchema();
nlohmann::json RawImageSchema();
nlohmann::json LogSchema();
// A robot's thresholds after a Rw: one number field per colour name ("blue", ...).
nlohmann::json ThresholdsSchema(const std::vector<std::string>& colours);
// One Rw: its cycle, the Rw time and the cycle's space.
nlohmann::json RwSchema();

// foxglove.Log's levels.
inline constexpr int kLogInfo = 2;
inline constexpr int kLogWarning = 3;

}  // namespace bioforage::cli::foxglove

#endif  // BIOFORAGE_CLI_FOXGLOVE_SCHEMAS_H_
