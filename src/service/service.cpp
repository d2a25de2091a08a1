#include "service/service.h"

#include <httplib.h>

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <thread>
#include <unordered_map>

#include "api/json.h"
#include "common/error.h"
#include "common/version.h"

namespace topomatch::service {

std::filesystem::path default_web_root() { return TOPOMATCH_WEB_DIR; }

namespace {

/// At most `workers` heavy requests run; at most `queue` more wait.
class WorkLimiter {
public:
  WorkLimiter(std::size_t workers, std::size_t queue) : workers_(workers), queue_(queue) {}

  /// Waits for a worker; false (503) when the queue is full or the wait times out.
  bool enter(std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    if (active_ >= workers_ && waiting_ >= queue_) return false;
    ++waiting_;
    const bool got = freed_.wait_for(lock, timeout, [&] { return active_ < workers_; });
    --waiting_;
    if (got) ++active_;
    return got;
  }
  void leave() {
    {
      std::lock_guard lock(mutex_);
      --active_;
    }
    freed_.notify_one();
  }

private:
  std::size_t workers_, queue_;
  std::size_t active_ = 0, waiting_ = 0;
  std::mutex mutex_;
  std::condition_variable freed_;
};

struct WebFile {
  std::string content;
  std::string mime;
};

const char* mime_of(const std::filesystem::path& path) {
  const std::string ext = path.extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json") return "application/json";
  if (ext == ".png") return "image/png";
  if (ext == ".svg") return "image/svg+xml";
  return "application/octet-stream";
}

/// Every regular file under `root` (at most 64 MiB in all), keyed by its URL path.
std::map<std::string, WebFile> read_web_files(const std::filesystem::path& root) {
  std::map<std::string, WebFile> files;
  std::error_code ec;
  if (root.empty() || !std::filesystem::is_directory(root, ec)) return files;
  std::uint64_t total = 0;
  for (auto it = std::filesystem::recursive_directory_iterator(root, ec);
       !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
    if (!it->is_regular_file(ec)) continue;
    total += it->file_size(ec);
    if (total > (std::uint64_t{64} << 20))
      throw InputError(fmt::format("{}: more than 64 MiB of page files", root.string()));
    std::ifstream in(it->path(), std::ios::binary);
    std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string key = "/" + std::filesystem::relative(it->path(), root).generic_string();
    files[key] = {std::move(content), mime_of(it->path())};
  }
  return files;
}

/// Model name -> class name of a PSB .cla.
std::unordered_map<std::string, std::string> read_classes(const std::filesystem::path& path,
                                                          std::vector<std::string>& names) {
  std::unordered_map<std::string, std::string> out;
  if (path.empty()) return out;
  const Classification cla = read_cla(path);
  for (const Classification::Class& c : cla.classes) {
    if (c.models.empty()) continue;
    names.push_back(c.name);
    for (const std::string& m : c.models) out[m] = c.name;
  }
  return out;
}

/// The reason of the statuses httplib sets itself (a request it refused).
std::string status_text(int status) {
  switch (status) {
    case 400:
      return "bad request";
    case 404:
      return "not found";
    case 405:
      return "method not allowed";
    case 408:
      return "request timeout";
    case 413:
      return "request too large (a raw mesh upload is sent as application/octet-stream)";
    case 414:
      return "URI too long";
    case 416:
      return "range not satisfiable";
    case 431:
      return "request header fields too large";
    case 503:
      return "service unavailable";
    default:
      return fmt::format("HTTP status {}", status);
  }
}

void send_json(httplib::Response& res, int status, const nlohmann::json& body) {
  res.status = status;
  res.set_content(body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), "application/json");
}

void send_error(httplib::Response& res, int status, const std::string& message) {
  send_json(res, status, {{"error", message}});
}

}  // namespace

struct Service::Impl {
  ServiceOptions options;
  httplib::Server server;
  WorkLimiter limiter;
  std::map<std::string, WebFile> web;
  std::vector<std::string> class_names;
  std::unordered_map<std::string, std::string> class_of;
  int port = 0;

  mutable std::mutex snapshot_mutex;
  std::shared_ptr<const api::ResidentDatabase> snapshot;
  std::atomic<std::uint64_t> generation{0};

  std::mutex thumbnail_mutex;
  std::unordered_map<std::string, std::shared_ptr<const std::string>> thumbnails;  ///< by model path

  std::mutex watcher_mutex;
  std::condition_variable watcher_wake;
  bool stopping = false;
  std::thread watcher, listener;

  explicit Impl(ServiceOptions o) : options(std::move(o)), limiter(options.workers, options.queue) {}

  std::shared_ptr<const api::ResidentDatabase> current() const {
    std::lock_guard lock(snapshot_mutex);
    return snapshot;
  }
  void watch();
  void reload_if_changed();
  void install_routes();
  void install_model_routes();
  void install_match_routes();
  nlohmann::json made_with(const api::ResidentDatabase& db, const MatchRequest& request) const;
  nlohmann::json class_of_json(const std::string& name) const;
  nlohmann::json request_params(const httplib::Request& req, std::optional<std::string>* upload_name,
                                std::string* upload) const;
  /// A search or compare request: its matching parameters and the upload, if any.
  struct MatchCall {
    MatchRequest request;
    std::optional<std::string> upload_name;
    std::string upload;
    /// The upload's file name without folders, the query's label.
    std::string upload_label() const { return std::filesystem::path(*upload_name).filename().string(); }
  };
  MatchCall match_call(const httplib::Request& req) const;
  TriMesh upload_mesh(const MatchCall& call) const;
  const Entry& model(const api::ResidentDatabase& db, const std::string& name) const;
  std::shared_ptr<const std::string> thumbnail(const Entry& entry);
  void search(const httplib::Request& req, httplib::Response& res);
  void compare(const httplib::Request& req, httplib::Response& res);
  void models(const httplib::Request& req, httplib::Response& res);
};

namespace {

using Handler = std::function<void(const httplib::Request&, httplib::Response&)>;

/// Runs `f`, mapping every error to a JSON answer; with `heavy`, only once a
/// worker is free (503 when the queue is full).
Handler guarded(Service::Impl& impl, bool heavy, Handler f) {
  return [&impl, heavy, f = std::move(f)](const httplib::Request& req, httplib::Response& res) {
    if (heavy && !impl.limiter.enter(impl.options.queue_timeout))
      return send_error(res, 503, "the service is busy; try again");
    struct Leave {
      WorkLimiter* limiter;
      ~Leave() {
        if (limiter) limiter->leave();
      }
    } leave{heavy ? &impl.limiter : nullptr};
    try {
      f(req, res);
    } catch (const RequestError& e) {
      send_error(res, e.status(), e.what());
    } catch (const InputError& e) {
      send_error(res, 400, e.what());
    } catch (const nlohmann::json::exception& e) {
      send_error(res, 400, e.what());
    } catch (const DatabaseError& e) {
      send_error(res, 500, std::string("database error: ") + e.what());
    } catch (const std::bad_alloc&) {
      send_error(res, 503, "out of memory");
    } catch (const std::exception& e) {
      send_error(res, 500, std::string("internal error: ") + e.what());
    }
  };
}

}  // namespace

void Service::Impl::watch() {
  std::unique_lock lock(watcher_mutex);
  while (!watcher_wake.wait_for(lock, options.reload_interval, [&] { return stopping; })) {
    lock.unlock();
    reload_if_changed();
    lock.lock();
  }
}

void Service::Impl::reload_if_changed() {
  const std::shared_ptr<const api::ResidentDatabase> old = current();
  if (!old->changed()) return;
  try {
    std::shared_ptr<const api::ResidentDatabase> fresh = api::open_resident_database(old->paths);
    {
      std::lock_guard lock(snapshot_mutex);
      snapshot = std::move(fresh);
    }
    ++generation;
    if (options.log) std::fprintf(stderr, "topomatch serve: reloaded, %zu models\n", current()->entries.size());
  } catch (const std::exception& e) {
    // Keep serving the previous snapshot; the next change is tried again.
    std::fprintf(stderr, "topomatch serve: reload failed, keeping %zu models: %s\n", old->entries.size(), e.what());
  }
}

nlohmann::json Service::Impl::made_with(const api::ResidentDatabase& db, const MatchRequest& request) const {
  Configuration c = preset_configuration(request.preset);
  c.pipeline = pipeline_options_for(db.params.mrg);  // the database's, as `search --json` records
  c.match = request.match;
  return api::provenance_json(c);
}

nlohmann::json Service::Impl::class_of_json(const std::string& name) const {
  auto it = class_of.find(name);
  return it == class_of.end() ? nlohmann::json(nullptr) : nlohmann::json(it->second);
}

const Entry& Service::Impl::model(const api::ResidentDatabase& db, const std::string& name) const {
  const Entry* e = api::find_resident_model(db, checked_model_name(name));
  if (!e) throw RequestError(404, fmt::format("no model named '{}'", name));
  return *e;
}

/// The parameters of a request: the query string, then a JSON body or the
/// fields of a multipart form; an uploaded mesh goes to *upload.
nlohmann::json Service::Impl::request_params(const httplib::Request& req, std::optional<std::string>* upload_name,
                                             std::string* upload) const {
  nlohmann::json params = params_to_json(Params(req.params.begin(), req.params.end()));
  if (req.method != "POST") return params;
  const std::string type = req.get_header_value("Content-Type");
  if (type.rfind("application/json", 0) == 0) {
    merge_params(params, parse_json_body(req.body, options.limits.max_upload_bytes));
  } else if (req.is_multipart_form_data()) {
    Params fields;
    for (const auto& [name, part] : req.files) {
      if (part.filename.empty()) {
        fields.emplace(name, part.content);
      } else if (name == "mesh" && !upload_name->has_value()) {
        *upload_name = part.filename;
        *upload = part.content;
      } else {
        throw RequestError(400, fmt::format("unexpected file field '{}' (the mesh goes in 'mesh')", name));
      }
    }
    merge_params(params, params_to_json(fields));
    if (!upload_name->has_value()) throw RequestError(400, "a multipart upload needs a file field 'mesh'");
  } else {
    auto it = params.find("filename");
    if (it == params.end() || !it->is_string())
      throw RequestError(400, "a raw upload needs ?filename=NAME.EXT naming its format");
    *upload_name = it->get<std::string>();
    *upload = req.body;
  }
  return params;
}

Service::Impl::MatchCall Service::Impl::match_call(const httplib::Request& req) const {
  MatchCall call;
  call.request = parse_match_request(request_params(req, &call.upload_name, &call.upload), options.limits);
  return call;
}

TriMesh Service::Impl::upload_mesh(const MatchCall& call) const {
  return parse_upload(std::as_bytes(std::span(call.upload)), *call.upload_name, options.limits);
}

void Service::Impl::search(const httplib::Request& req, httplib::Response& res) {
  Stopwatch watch;
  const MatchCall call = match_call(req);
  const MatchRequest& r = call.request;
  const std::shared_ptr<const api::ResidentDatabase> db = current();
  api::ResidentSearch s;
  std::string query;
  if (call.upload_name) {
    if (!r.model.empty()) throw RequestError(400, "give either a model or an upload, not both");
    const TriMesh mesh = upload_mesh(call);
    query = call.upload_label();
    s = api::search_resident(db, mesh, query, r.search);
  } else {
    if (r.model.empty()) throw RequestError(400, "a search needs a model name (model=NAME) or an uploaded mesh");
    model(*db, r.model);  // 404 for an unknown name
    query = r.model;
    s = api::search_resident(db, r.model, r.search);
  }
  nlohmann::json out = api::search_json(query, r.search, s);
  for (auto& hit : out["results"]) hit["class"] = class_of_json(hit["name"].get<std::string>());
  out["made_with"] = made_with(*db, r);
  out["snapshot"] = {{"models", db->entries.size()}, {"load_ms", db->load_ms}};
  out["time_ms"]["total"] = watch.lap();
  send_json(res, 200, out);
}

void Service::Impl::compare(const httplib::Request& req, httplib::Response& res) {
  Stopwatch watch;
  const MatchCall call = match_call(req);
  const MatchRequest& r = call.request;
  const std::shared_ptr<const api::ResidentDatabase> db = current();
  if (r.b.empty()) throw RequestError(400, "a compare needs b=NAME (and a=NAME or an uploaded mesh)");
  api::CompareSide b{r.b, &model(*db, r.b), nullptr};
  api::CompareSide a;
  std::optional<TriMesh> mesh;
  if (call.upload_name) {
    if (!r.a.empty()) throw RequestError(400, "give either a=NAME or an upload, not both");
    mesh = upload_mesh(call);
    a = {call.upload_label(), nullptr, &*mesh};
  } else {
    if (r.a.empty()) throw RequestError(400, "a compare needs a=NAME or an uploaded mesh");
    a = {r.a, &model(*db, r.a), nullptr};
  }
  const api::PartComparison c = api::compare_resident(*db, a, b, r.match);
  nlohmann::json out = api::parts_json(a.label, b.label, c);
  out["a_class"] = class_of_json(a.label);
  out["b_class"] = class_of_json(b.label);
  out["made_with"] = made_with(*db, r);
  out["time_ms"] = {{"total", watch.lap()}};
  send_json(res, 200, out);
}

void Service::Impl::models(const httplib::Request& req, httplib::Response& res) {
  const PageRequest page =
      parse_page_request(params_to_json(Params(req.params.begin(), req.params.end())), options.limits);
  const std::shared_ptr<const api::ResidentDatabase> db = current();
  std::vector<bool> selected;
  if (!page.class_name.empty()) {
    if (std::find(class_names.begin(), class_names.end(), page.class_name) == class_names.end())
      throw RequestError(404, fmt::format("no class named '{}'", page.class_name));
    for (const Entry& e : db->entries) selected.push_back(class_of_json(e.name) == page.class_name);
  }
  nlohmann::json out = api::models_json(*db, page.offset, page.limit, selected);
  for (auto& item : out["items"]) item["class"] = class_of_json(item["name"].get<std::string>());
  send_json(res, 200, out);
}

std::shared_ptr<const std::string> Service::Impl::thumbnail(const Entry& entry) {
  {
    std::lock_guard lock(thumbnail_mutex);
    if (auto it = thumbnails.find(entry.path); it != thumbnails.end()) return it->second;
  }
  const std::vector<std::byte> png = api::model_thumbnail(entry, options.thumbnail_size);
  auto bytes = std::make_shared<const std::string>(reinterpret_cast<const char*>(png.data()), png.size());
  std::lock_guard lock(thumbnail_mutex);
  if (thumbnails.size() < options.max_cached_thumbnails) thumbnails.emplace(entry.path, bytes);
  return bytes;
}

void Service::Impl::install_model_routes() {
  server.Get("/api/models", guarded(*this, false, [this](const auto& req, auto& res) { models(req, res); }));
  server.Get("/api/classes", guarded(*this, false, [this](const auto&, auto& res) {
               send_json(res, 200, {{"classes", class_names}});
             }));
  server.Get(R"(/api/models/([^/]+)/mesh)", guarded(*this, true, [this](const auto& req, auto& res) {
               const std::shared_ptr<const api::ResidentDatabase> db = current();
               const Entry& e = model(*db, req.matches[1].str());
               nlohmann::json out = api::mesh_json(api::model_mesh(e));
               out["name"] = e.name;
               send_json(res, 200, out);
             }));
  server.Get(R"(/api/models/([^/]+)/thumbnail\.png)", guarded(*this, true, [this](const auto& req, auto& res) {
               const std::shared_ptr<const api::ResidentDatabase> db = current();
               const std::shared_ptr<const std::string> png = thumbnail(model(*db, req.matches[1].str()));
               res.set_header("Cache-Control", "max-age=3600");
               res.set_content(*png, "image/png");
             }));
}

void Service::Impl::install_match_routes() {
  for (const char* path : {"/api/search", "/api/compare"}) {
    const bool is_search = std::string_view(path) == "/api/search";
    auto handler = guarded(*this, true, [this, is_search](const auto& req, auto& res) {
      is_search ? search(req, res) : compare(req, res);
    });
    server.Get(path, handler);
    server.Post(path, handler);
  }
}

void Service::Impl::install_routes() {
  server.Get(
      "/api/health", guarded(*this, false, [this](const auto&, auto& res) {
        const std::shared_ptr<const api::ResidentDatabase> db = current();
        send_json(res, 200, {{"status", "ok"}, {"models", db->entries.size()}, {"generation", generation.load()}});
      }));
  server.Get("/api/version", guarded(*this, false, [this](const auto&, auto& res) {
               const std::shared_ptr<const api::ResidentDatabase> db = current();
               MatchRequest defaults = parse_match_request(nlohmann::json::object(), options.limits);
               send_json(res, 200,
                         {{"version", version_string()},
                          {"made_with", made_with(*db, defaults)},
                          {"viewer", web.count("/three/three.module.js") > 0},
                          {"classes", !class_names.empty()}});
             }));
  install_model_routes();
  install_match_routes();
  server.Get(R"(/.*)", [this](const httplib::Request& req, httplib::Response& res) {
    auto it = web.find(req.path == "/" ? std::string("/index.html") : req.path);
    if (it == web.end()) return send_error(res, 404, fmt::format("nothing at {}", req.path.substr(0, 200)));
    res.set_content(it->second.content, it->second.mime.c_str());
  });
}

Service::Service(ServiceOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {
  Impl& s = *impl_;
  const ServiceOptions& o = s.options;
  if (o.workers < 1 || o.http_threads < 2 || o.port < 0 || o.port > 65535 || o.thumbnail_size < 16 ||
      o.thumbnail_size > 1024)
    throw InputError("serve: workers >= 1, http threads >= 2, port in [0, 65535], thumbnails in [16, 1024] pixels");
  std::signal(SIGPIPE, SIG_IGN);  // a client that disconnects must not end the process
  std::vector<std::filesystem::path> files{o.database};
  files.insert(files.end(), o.more_databases.begin(), o.more_databases.end());
  s.snapshot = api::open_resident_database(files);
  s.class_of = read_classes(o.classes, s.class_names);
  s.web = read_web_files(o.web_root);
  s.install_routes();
  s.server.set_error_handler(httplib::Server::HandlerWithResponse(
      [](const httplib::Request&, httplib::Response& res) -> httplib::Server::HandlerResponse {
        if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
        send_error(res, res.status, status_text(res.status));
        return httplib::Server::HandlerResponse::Handled;
      }));
  s.server.set_payload_max_length(o.limits.max_upload_bytes + (64u << 10));  // room for multipart headers
  s.server.set_read_timeout(std::chrono::duration_cast<std::chrono::seconds>(o.io_timeout).count(),
                            (o.io_timeout.count() % 1000) * 1000);
  s.server.set_write_timeout(std::chrono::duration_cast<std::chrono::seconds>(o.io_timeout).count(),
                             (o.io_timeout.count() % 1000) * 1000);
  s.server.set_keep_alive_timeout(2);
  s.server.set_tcp_nodelay(true);
  const std::size_t threads = o.http_threads;
  s.server.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  if (o.log)
    s.server.set_logger([](const httplib::Request& req, const httplib::Response& res) {
      std::fprintf(stderr, "%s %s %d\n", req.method.c_str(), req.path.substr(0, 200).c_str(), res.status);
    });
  s.port = o.port == 0 ? s.server.bind_to_any_port(o.host) : (s.server.bind_to_port(o.host, o.port) ? o.port : -1);
  if (s.port <= 0) throw InputError(fmt::format("serve: cannot listen on {}:{}", o.host, o.port));
}

Service::~Service() { stop(); }

int Service::port() const { return impl_->port; }

void Service::run() {
  Impl& s = *impl_;
  if (s.options.reload_interval.count() > 0 && !s.watcher.joinable()) s.watcher = std::thread([&s] { s.watch(); });
  s.server.listen_after_bind();
}

void Service::start() {
  auto finished = std::make_shared<std::atomic<bool>>(false);
  impl_->listener = std::thread([this, finished] {
    run();
    *finished = true;
  });
  while (!impl_->server.is_running() && !*finished) std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

void Service::stop() {
  Impl& s = *impl_;
  s.server.stop();
  if (s.listener.joinable()) s.listener.join();
  {
    std::lock_guard lock(s.watcher_mutex);
    s.stopping = true;
  }
  s.watcher_wake.notify_all();
  if (s.watcher.joinable()) s.watcher.join();
}

std::shared_ptr<const api::ResidentDatabase> Service::snapshot() const { return impl_->current(); }

std::uint64_t Service::generation() const { return impl_->generation.load(); }

}  // namespace topomatch::service
