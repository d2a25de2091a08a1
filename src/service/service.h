#pragma once
// `topomatch serve`: the HTTP shape-search service (docs/service.md). It reads
// a database once (api::open_resident_database), answers JSON requests
// (search by model name or uploaded mesh, compare with corresponding parts,
// model listing, meshes, thumbnails, health, version) and serves the web page
// of web/. A front end: it parses requests (service/request.h), calls
// api/api.h and api/json.h, and sends the result.
//
// Layer: above api, below cli (scripts/check-layers).

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "api/api.h"
#include "service/request.h"

namespace topomatch::service {

/// The folder of the page's files (index.html, app.js, three/...) that the
/// build tree holds: CMake copies web/ and three.js there.
std::filesystem::path default_web_root();

struct ServiceOptions {
  std::filesystem::path database = default_database_name;
  /// More databases served together with `database` as one (shards of a
  /// collection: same parameters, no path in two; db/shards.h).
  std::vector<std::filesystem::path> more_databases;
  std::string host = "127.0.0.1";  ///< loopback unless told otherwise
  int port = 8080;                 ///< 0: any free port (Service::port() tells which)
  std::filesystem::path classes;   ///< optional PSB .cla: classes of the models, the page's class filter
  std::filesystem::path web_root = default_web_root();  ///< page files, read once at start; none: no page
  RequestLimits limits;
  std::size_t workers = 2;                           ///< searches, compares, meshes and thumbnails computed at once
  std::size_t queue = 8;                             ///< requests waiting for a worker; one more gets 503
  std::size_t http_threads = 12;                     ///< connections served at once
  std::chrono::milliseconds io_timeout{10'000};      ///< reading or writing one request (slow clients)
  std::chrono::milliseconds queue_timeout{30'000};   ///< longest wait for a worker, then 503
  std::chrono::milliseconds reload_interval{1'000};  ///< how often the database file is checked; 0 never
  int thumbnail_size = 160;                          ///< pixels per side
  std::size_t max_cached_thumbnails = 20'000;
  bool log = false;  ///< one line per request on stderr
};

/// A running service. Not copyable; stop() (or the destructor) ends it.
class Service {
public:
  /// Reads the database, the .cla and the page, and binds host:port. Sets
  /// SIGPIPE to be ignored (process-wide): a client that hangs up must not end
  /// the process.
  /// Throws DatabaseError as open_resident_database, InputError for a bad
  /// .cla, an option out of range, or when the address cannot be bound.
  explicit Service(ServiceOptions options);
  Service(const Service&) = delete;
  Service& operator=(const Service&) = delete;
  ~Service();

  int port() const;
  /// Serves on the calling thread until stop().
  void run();
  /// Serves on a background thread; returns once it accepts connections (or
  /// serving ended at once).
  void start();
  /// Stops accepting, finishes running requests, stops the reload watcher.
  void stop();

  /// The snapshot new requests use.
  std::shared_ptr<const api::ResidentDatabase> snapshot() const;
  /// 0 at start, +1 at every reload.
  std::uint64_t generation() const;

  struct Impl;

private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace topomatch::service
