// topomatch serve --db FILE... [--host 127.0.0.1] [--port 8080] [--cla FILE] [--web DIR]

#include <fmt/format.h>

#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "cli/options.h"
#include "service/service.h"

namespace topomatch::cli {

void add_serve_command(CLI::App& app, Registry& registry) {
  auto options = std::make_shared<service::ServiceOptions>();
  auto reload_ms = std::make_shared<long>(options->reload_interval.count());
  auto dbs = std::make_shared<std::vector<std::string>>(1, options->database.string());
  CLI::App* cmd = app.add_subcommand("serve", "Answer searches over HTTP, with a web page (docs/service.md)");
  add_databases_flag(*cmd, *dbs);
  cmd->add_option("--host", options->host, "Address to listen on (loopback unless told otherwise)")
      ->capture_default_str();
  cmd->add_option("--port", options->port, "Port (0: any free port)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  cmd->add_option("--cla", options->classes, "PSB .cla classification: classes of the models, a class filter")
      ->check(CLI::ExistingFile);
  cmd->add_option("--web", options->web_root, "Folder of the page's files")->capture_default_str();
  cmd->add_option("--workers", options->workers, "Searches, compares and thumbnails computed at once")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd->add_option("--queue", options->queue, "Requests waiting for a worker before 503")
      ->check(CLI::Range(0, 4096))
      ->capture_default_str();
  cmd->add_option("--max-upload", options->limits.max_upload_bytes, "Largest uploaded mesh, bytes")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 32))
      ->capture_default_str();
  cmd->add_option("--reload-ms", *reload_ms, "How often to check the database for new models, ms (0: never)")
      ->check(CLI::Range(0L, 3'600'000L))
      ->capture_default_str();
  registry[cmd] = [options, reload_ms, dbs] {
    options->reload_interval = std::chrono::milliseconds(*reload_ms);
    options->database = dbs->front();
    options->more_databases = more_databases(*dbs);
    options->log = true;
    service::Service server(*options);
    std::fprintf(stderr, "%s",
                 fmt::format("topomatch serve: {} models of {} at http://{}:{}/\n", server.snapshot()->entries.size(),
                             server.snapshot()->label(), options->host, server.port())
                     .c_str());
    server.run();
  };
}

}  // namespace topomatch::cli
