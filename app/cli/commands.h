// The subcommands of the `bioforage` tool. Each parses its flags with CLI11 through
// process/flags.h (`bioforage COMMAND --help` lists them) and returns the process exit code
// (core/exit_codes.h): 0 success, 2 bad input (kExitBadInput), 1 any other failure.
#ifndef BIOFORAGE_CLI_COMMANDS_H_
#define BIOFORAGE_CLI_COMMANDS_H_

#include <string>

namespace bioforage::cli {

// argv[0] is the subcommand's name; the rest are its arguments.
int RunMain(int argc, char** argv);       // bioforage run: one experiment, all processes
int RecordMain(int argc, char** argv);    // bioforage record FILE: print a run record
int RenderMain(int argc, char** argv);    // bioforage render RECORD --out FILE: pictures
int CampaignMain(int argc, char** argv);  // bioforage campaign SPEC --jobs J --out DIR
int ReportMain(int argc, char** argv);    // bioforage report DIR
int TopicsMain(int argc, char** argv);    // bioforage topics: a domain's topics, endpoints, rates
int EchoMain(int argc, char** argv);      // bioforage echo TOPIC: its samples, one line each
int CertsMain(int argc, char** argv);     // bioforage certs DIR: DDS Security credentials
int BenchMain(int argc, char** argv);     // bioforage bench: speed against the DDS floor

// docs/outputs.md's topic table (Markdown), generated from the topic table of app/cli/topics.cc.
std::string TopicTableMarkdown();

}  // namespace bioforage::cli

#endif  // BIOFORAGE_CLI_COMMANDS_H_
