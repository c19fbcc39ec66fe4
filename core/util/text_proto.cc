#include "core/util/text_proto.h"

#include <google/protobuf/io/tokenizer.h>

#include "core/config.h"

namespace bioforage {
namespace {

// Keeps the first parse error with its 1-based line (the parser reports 0-based lines).
class FirstError : public google::protobuf::io::ErrorCollector {
 public:
  void AddError(int line, google::protobuf::io::ColumnNumber column,
                const std::string& message) override {
    if (line_ > 0) return;
    line_ = line + 1;
    message_ = "column " + std::to_string(column + 1) + ": " + message;
  }
  void AddWarning(int, google::protobuf::io::ColumnNumber, const std::string&) override {}
  int line() const { return line_; }
  const std::string& message() const { return message_; }

 private:
  int line_ = 0;
  std::string message_ = "cannot parse the file";
};

}  // namespace

void ParseTextProto(const std::string& text, const std::string& name,
                    google::protobuf::Message* message,
                    google::protobuf::TextFormat::ParseInfoTree* tree) {
  google::protobuf::TextFormat::Parser parser;
  FirstError errors;
  parser.RecordErrorsTo(&errors);
  if (tree != nullptr) parser.WriteLocationsTo(tree);
  if (!parser.ParseFromString(text, message)) {
    throw ConfigError(name, errors.line(), errors.message());
  }
}

}  // namespace bioforage
