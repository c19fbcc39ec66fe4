#include "app/cli/foxglove_schemas.h"

namespace bioforage::cli::foxglove {
namespace {

using Json = nlohmann::json;

Json Type(const char* type) { return {{"type", type}}; }
Json Object(const char* title, Json properties) {
  Json o = {{"type", "object"}, {"properties", std::move(properties)}};
  if (title != nullptr) o["title"] = title;
  return o;
}
Json Array(Json items) { return {{"type", "array"}, {"items", std::move(items)}}; }
Json Message(const char* title, Json properties) {
  Json o = Object(title, std::move(properties));
  o["$schema"] = "https://json-schema.org/draft/2020-12/schema";
  return o;
}

Json Time(const char* title = "time") {
  return Object(title, {{"sec", Type("integer")}, {"nsec", Type("integer")}});
}
Json Vector3() {
  return Object("foxglove.Vector3",
                {{"x", Type("number")}, {"y", Type("number")}, {"z", Type("number")}});
}
Json Quaternion() {
  return Object(
      "foxglove.Quaternion",
      {{"x", Type("number")}, {"y", Type("number")}, {"z", Type("number")}, {"w", Type("number")}});
}
Json Pose() {
  return Object("foxglove.Pose", {{"position", Vector3()}, {"orientation", Quaternion()}});
}
Json Color() {
  return Object(
      "foxglove.Color",
      {{"r", Type("number")}, {"g", Type("number")}, {"b", Type("number")}, {"a", Type("number")}});
}

Json SceneEntity() {
  const Json cube =
      Object("foxglove.CubePrimitive", {{"pose", Pose()}, {"size", Vector3()}, {"color", Color()}});
  const Json cylinder = Object("foxglove.CylinderPrimitive", {{"pose", Pose()},
                                                              {"size", Vector3()},
                                                              {"bottom_scale", Type("number")},
                                                              {"top_scale", Type("number")},
                                                              {"color", Color()}});
  const Json text = Object("foxglove.TextPrimitive", {{"pose", Pose()},
                                                      {"billboard", Type("boolean")},
                                                      {"font_size", Type("number")},
                                                      {"scale_invariant", Type("boolean")},
                                                      {"color", Color()},
                                                      {"text", Type("string")}});
  const Json key_value =
      Object("foxglove.KeyValuePair", {{"key", Type("string")}, {"value", Type("string")}});
  Json properties = {{"timestamp", Time()},
                     {"frame_id", Type("string")},
                     {"id", Type("string")},
                     {"lifetime", Time("duration")},
                     {"frame_locked", Type("boolean")},
                     {"metadata", Array(key_value)},
                     {"cubes", Array(cube)},
                     {"cylinders", Array(cylinder)},
                     {"texts", Array(text)}};
  // The primitives bioforage draws none of: always empty.
  for (const char* unused : {"arrows", "spheres", "lines", "triangles", "models"}) {
    properties[unused] = Array(Object(nullptr, Json::object()));
  }
  return Object("foxglove.SceneEntity", std::move(properties));
}

}  // namespace

Json SceneUpdateSchema() {
  const Json deletion =
      Object("foxglove.SceneEntityDeletion",
             {{"timestamp", Time()}, {"type", Type("integer")}, {"id", Type("string")}});
  return Message("foxglove.SceneUpdate",
                 {{"deletions", Array(deletion)}, {"entities", Array(SceneEntity())}});
}

Json FrameTransformsSchema() {
  const Json transform = Object("foxglove.FrameTransform", {{"timestamp", Time()},
                                                            {"parent_frame_id", Type("string")},
                                                            {"child_frame_id", Type("string")},
                                                            {"translation", Vector3()},
                                                            {"rotation", Quaternion()}});
  return Message("foxglove.FrameTransforms", {{"transforms", Array(transform)}});
}

Json RawImageSchema() {
  return Message("foxglove.RawImage",
                 {{"timestamp", Time()},
                  {"frame_id", Type("string")},
                  {"width", Type("integer")},
                  {"height", Type("integer")},
                  {"encoding", Type("string")},
                  {"step", Type("integer")},
                  {"data", {{"type", "string"}, {"contentEncoding", "base64"}}}});
}

Json LogSchema() {
  return Message("foxglove.Log", {{"timestamp", Time()},
                                  {"level", Type("integer")},
                                  {"message", Type("string")},
                                  {"name", Type("string")},
                                  {"file", Type("string")},
                                  {"line", Type("integer")}});
}

Json ThresholdsSchema(const std::vector<std::string>& colours) {
  Json properties = {{"timestamp", Time()}, {"robot", Type("integer")}, {"cycle", Type("integer")}};
  for (const std::string& c : colours) properties[c] = Type("number");
  return Message("bioforage.Thresholds", std::move(properties));
}

Json RwSchema() {
  return Message("bioforage.Rw", {{"timestamp", Time()},
                                  {"cycle", Type("integer")},
                                  {"rw_time_s", Type("number")},
                                  {"space", Type("number")},
                                  {"distance_m", Array(Type("number"))}});
}

}  // namespace bioforage::cli::foxglove
