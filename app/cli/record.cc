// bioforage record FILE [--only KIND]: prints a run record, one entry per line in Protobuf text
// format (the header's config in full first). A file with no whole entry (empty, or only a cut
// header) is no record: exit 2; a record that holds only its header prints it and says on stderr
// that it holds nothing else (exit 0). With --mcap OUT it writes the record as an MCAP file for
// Foxglove instead (app/cli/record_mcap.h).
#include <google/protobuf/text_format.h>

#include <cstdio>
#include <string>

#include "app/cli/commands.h"
#include "app/cli/record_mcap.h"
#include "core/record_io.h"
#include "process/flags.h"

namespace bioforage::cli {
namespace {

void PrintEntry(const record::RecordEntry& e, const std::string& only) {
  const auto* field = e.GetDescriptor()->FindFieldByNumber(e.entry_case());
  if (field == nullptr) return;  // ReadRecord passes on no entry of an unknown kind
  const std::string kind = field->name();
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

int PrintRecord(const std::string& path, const std::string& only) {
  RecordReadStats stats;
  bool complete = false;
  int64_t headers = 0;
  try {
    complete = ReadRecord(
        path,
        [&](const record::RecordEntry& e) {
          headers += e.has_header() ? 1 : 0;
          PrintEntry(e, only);
        },
        &stats);
  } catch (const std::runtime_error& e) {  // unreadable, or not a record: bad input
    std::fprintf(stderr, "bioforage record: %s\n", e.what());
    return kExitBadInput;
  }
  if (!complete) {
    std::fprintf(stderr, "bioforage record: warning: %s\n", DescribeSkipped(path, stats).c_str());
  }
  if (stats.entries == 0) {
    std::fprintf(stderr, "bioforage record: %s is not a record: %s\n", path.c_str(),
                 stats.bytes_skipped == 0 ? "it is empty (0 bytes)" : "it holds no whole entry");
    return kExitBadInput;
  }
  if (stats.entries == headers) {
    std::fprintf(stderr, "bioforage record: %s holds only its header: no entries recorded\n",
                 path.c_str());
  }
  return kExitOk;
}

// --mcap OUT: the record as MCAP; not a record, or OUT not writable: exit 2.
int WriteMcap(const std::string& path, const std::string& mcap) {
  McapExport written;
  try {
    written = ExportMcap(path, mcap);
  } catch (const std::exception& e) {  // not a record, a bad config in it, OUT not writable
    std::fprintf(stderr, "bioforage record: %s\n", e.what());
    return kExitBadInput;
  }
  if (!written.complete) {
    std::fprintf(stderr, "bioforage record: warning: %s\n",
                 DescribeSkipped(path, written.read).c_str());
  }
  std::printf("%s\n", DescribeExport(mcap, written).c_str());
  return kExitOk;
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
  std::string mcap;
  app.add_option("RECORD", path, "The run record, DIR/run.pb")->required()->type_name("FILE");
  flags::Option* only_opt =
      app.add_option("--only", only, "Print only the entries of this kind; default: every entry")
          ->check(flags::IsMember({"header", "poses", "retrieval", "cycle", "telemetry", "liveness",
                                   "end", "fault", "stall_poses"}))
          ->type_name("KIND");
  app.add_option("--mcap", mcap,
                 "Write the record as an MCAP file for Foxglove (scene, poses, camera frames, "
                 "thresholds, Rw, events; docs/outputs.md) instead of printing it")
      ->type_name("OUT.mcap")
      ->excludes(only_opt);
  app.footer(
      "Exit codes: 0 read (a truncated or corrupt stretch, or an entry of an unknown kind, is "
      "skipped and reported on stderr; a record holding only its header says so), 2 not a record "
      "(no header first, empty, no whole entry, another format version).");
  return RunApp(app, common, argc, argv,
                [&] { return mcap.empty() ? PrintRecord(path, only) : WriteMcap(path, mcap); });
}

}  // namespace bioforage::cli
