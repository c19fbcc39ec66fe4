// bioforage record FILE [--only KIND]: prints a run record, one entry per line in Protobuf text
// format (the header's config in full first).
#include <google/protobuf/text_format.h>

#include <cstdio>
#include <cstring>
#include <string>

#include "app/cli/commands.h"
#include "core/config.h"
#include "process/process.h"
#include "core/record_io.h"

namespace bioforage::cli {

int RecordMain(int argc, char** argv) {
  constexpr char kUsage[] =
      "usage: bioforage record RUN.pb [--only "
      "header|poses|retrieval|cycle|telemetry|liveness|end]\n";
  try {
    const Flags flags(argc, argv, {"only"}, {});
    if (flags.positional().size() != 1) throw UsageError("give one record file");
    const std::string only = flags.Get("only");
    const std::string path = flags.positional()[0];
    long long entries = 0;
    const bool complete = ReadRecord(path, [&](const record::RecordEntry& e) {
      ++entries;
      const auto* field = e.GetDescriptor()->FindFieldByNumber(e.entry_case());
      const std::string kind = field != nullptr ? field->name() : "unknown";
      if (!only.empty() && kind != only) return;
      std::string text;
      if (e.has_header()) {
        google::protobuf::TextFormat::PrintToString(e.header(), &text);
        std::printf("header {\n%s}\n", text.c_str());
        return;
      }
      google::protobuf::TextFormat::Printer printer;
      printer.SetSingleLineMode(true);
      const auto* refl = e.GetReflection();
      printer.PrintToString(refl->GetMessage(e, field), &text);
      std::printf("%s { %s}\n", kind.c_str(), text.c_str());
    });
    if (!complete) {
      std::fprintf(stderr,
                   "bioforage record: %s ends in a truncated entry after %lld entries "
                   "(the run died while writing it)\n",
                   path.c_str(), entries);
    }
    return 0;
  } catch (const UsageError& e) {
    std::fprintf(stderr, "bioforage record: %s\n%s", e.what(), kUsage);
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bioforage record: %s\n", e.what());
    return kExitBadInput;
  }
}

}  // namespace bioforage::cli
