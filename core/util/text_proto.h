// Reading Protobuf text format with errors a person can act on: "file:line: what is wrong".
// Every text-format file of the project (experiment configs, campaign specs, agent states) is
// parsed through here.
#ifndef BIOFORAGE_CORE_UTIL_TEXT_PROTO_H_
#define BIOFORAGE_CORE_UTIL_TEXT_PROTO_H_

#include <google/protobuf/message.h>
#include <google/protobuf/text_format.h>

#include <string>

namespace bioforage {

// Parses `text` into *message; `name` is the file name used in errors. If `tree` is given, the
// location of every field is recorded into it (for errors found later, at the field's line).
// Throws ConfigError(name, line, "column C: message") at the first parse error.
void ParseTextProto(const std::string& text, const std::string& name,
                    google::protobuf::Message* message,
                    google::protobuf::TextFormat::ParseInfoTree* tree = nullptr);

}  // namespace bioforage

#endif  // BIOFORAGE_CORE_UTIL_TEXT_PROTO_H_
