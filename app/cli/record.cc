// bioforage record FILE [--only KIND]: prints a run record, one entry per line in Protobuf text
// format (the header's config in full first).
#include <google/protobuf/text_format.h>

#include <cstdio>
#include <string>

#include "app/cli/commands.h"
#include "core/record_io.h"
#include "process/flags.h"

namespace bioforage::cli {
namespace {

void PrintEntry(const record::RecordEntry& e, const std::string& only) {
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
  printer.PrintToString(e.GetReflection()->GetMessage(e, field), &text);
  std::printf("%s { %s}\n", kind.c_str(), text.c_str());
}

}  // namespace

int RecordMain(int argc, char** argv) {
  flags::App app(
      "bioforage record: prints a run record (DIR/run.pb), one entry per line in "
      "Protobuf text format, the header's config in full first",
      "bioforage record");
  CommonFlags common;
  AddCommonFlags(app, "bioforage record", &common);
  std::string path;
  std::string only;
  app.add_option("RECORD", path, "The run record, DIR/run.pb")->required()->type_name("FILE");
  app.add_option("--only", only, "Print only the entries of this kind; default: every entry")
      ->check(flags::IsMember(
          {"header", "poses", "retrieval", "cycle", "telemetry", "liveness", "end", "fault"}))
      ->type_name("KIND");
  app.footer(
      "Exit codes: 0 read (a truncated or corrupt stretch is skipped and reported on stderr), 2 "
      "not a record.");
  return RunApp(app, common, argc, argv, [&] {
    RecordReadStats stats;
    bool complete = false;
    try {
      complete = ReadRecord(
          path, [&](const record::RecordEntry& e) { PrintEntry(e, only); }, &stats);
    } catch (const std::runtime_error& e) {  // unreadable, or not a record: bad input
      std::fprintf(stderr, "bioforage record: %s\n", e.what());
      return kExitBadInput;
    }
    if (!complete) {
      std::fprintf(stderr,
                   "bioforage record: warning: %s: read %lld whole entries (%lld bytes), skipped "
                   "%lld bytes: %s\n",
                   path.c_str(), static_cast<long long>(stats.entries),
                   static_cast<long long>(stats.bytes_read),
                   static_cast<long long>(stats.bytes_skipped), stats.why.c_str());
    }
    return kExitOk;
  });
}

}  // namespace bioforage::cli
