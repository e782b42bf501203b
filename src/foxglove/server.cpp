#include "glassfuse/foxglove/server.hpp"

#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <set>
#include <thread>

namespace glassfuse::foxglove {

namespace {

using WsServer = websocketpp::server<websocketpp::config::asio>;
using Hdl = websocketpp::connection_hdl;

// A client that read nothing for a while has a full socket: look again this often whether it
// drained, rather than waking for every frame published meanwhile.
constexpr std::chrono::milliseconds kServerRetryPeriod{10};
// Incoming text frames are small JSON requests; anything bigger is refused by websocketpp (close 1009).
constexpr size_t kServerMaxClientMessage = 1u << 20;
// Parameter requests waiting for the node; more are refused with a status (a client spamming
// requests must not queue unbounded work).
constexpr size_t kServerMaxParameterJobs = 32;

}  // namespace

// Outside the anonymous namespace: Server::Impl holds it, and GCC's -Wsubobject-linkage refuses a
// member of anonymous type where this file is not the translation unit's main file (unity builds).
struct ServerClient {
  uint64_t id = 0;
  Hdl hdl;
  std::string remote;
  std::map<SubscriptionId, ChannelId> subscriptions;
  std::map<ChannelId, SubscriptionId> by_channel;
  SendQueue queue;
  bool pump_posted = false;
  bool retry_armed = false;
  bool warned_drop = false;
  bool parameters_all = false;
  std::set<std::string> parameter_names;
  uint64_t sent = 0;
  std::unique_ptr<asio::steady_timer> retry;

  explicit ServerClient(const SendQueueLimits& limits) : queue(limits) {}
};

struct Server::Impl {
  explicit Impl(ServerOptions o) : options(std::move(o)) {}

  ServerOptions options;
  WsServer ws;
  std::thread io_thread;
  std::atomic<bool> io_done{false};
  uint16_t bound_port = 0;
  std::string session_id;

  mutable std::mutex mutex;  // everything below
  std::map<Hdl, std::shared_ptr<ServerClient>, std::owner_less<Hdl>> clients;
  std::map<ChannelId, Channel> channels;
  ChannelId next_channel = 1;
  uint64_t next_client = 1;
  ServerTotals counts;

  std::thread parameter_thread;
  std::mutex parameter_mutex;
  std::condition_variable parameter_cv;
  std::deque<std::function<void()>> parameter_jobs;
  bool parameter_stopping = false;

  bool offers_parameters() const { return options.parameters.get && options.parameters.set; }

  std::vector<std::string> capabilities() const {
    std::vector<std::string> c;
    if (offers_parameters()) c.push_back("parameters");
    if (offers_parameters() && options.parameters_subscribe) c.push_back("parametersSubscribe");
    return c;
  }

  // Under mutex: queue a text message and make sure a pump runs on the network thread.
  void queue_control(const std::shared_ptr<ServerClient>& c, std::string text) {
    c->queue.push_control(std::move(text));
    schedule_pump(c);
  }

  void schedule_pump(const std::shared_ptr<ServerClient>& c) {
    if (c->pump_posted) return;
    c->pump_posted = true;
    std::weak_ptr<ServerClient> weak = c;
    asio::post(ws.get_io_service(), [this, weak] {
      if (auto s = weak.lock()) pump(s);
    });
  }

  // Network thread: hand queued messages to the socket until it holds socket_high_water bytes;
  // then look again later (a timer), while newer frames replace older ones in the queue.
  void pump(const std::shared_ptr<ServerClient>& c) {
    for (;;) {
      WsServer::connection_ptr con;
      std::optional<OutgoingMessage> m;
      {
        std::lock_guard<std::mutex> lock(mutex);
        c->pump_posted = false;
        std::error_code ec;
        con = ws.get_con_from_hdl(c->hdl, ec);
        if (ec || con->get_state() != websocketpp::session::state::open) return;
        if (con->get_buffered_amount() >= options.socket_high_water) {
          arm_retry(c);
          return;
        }
        m = c->queue.pop();
        if (!m) return;
        ++c->sent;
      }
      const std::error_code ec = con->send(
          m->bytes->data(), m->bytes->size(), m->binary ? websocketpp::frame::opcode::binary : websocketpp::frame::opcode::text);
      if (ec) return;  // the connection is closing; its close handler cleans up
    }
  }

  void arm_retry(const std::shared_ptr<ServerClient>& c) {  // under mutex
    if (c->retry_armed) return;
    c->retry_armed = true;
    if (!c->retry) c->retry = std::make_unique<asio::steady_timer>(ws.get_io_service());
    c->retry->expires_after(kServerRetryPeriod);
    std::weak_ptr<ServerClient> weak = c;
    c->retry->async_wait([this, weak](const std::error_code& ec) {
      auto s = weak.lock();
      if (!s) return;
      {
        std::lock_guard<std::mutex> lock(mutex);
        s->retry_armed = false;
      }
      if (!ec) pump(s);
    });
  }

  bool validate(Hdl hdl) {
    std::error_code ec;
    auto con = ws.get_con_from_hdl(hdl, ec);
    if (ec) return false;
    const auto& offered = con->get_requested_subprotocols();
    if (std::find(offered.begin(), offered.end(), kSubprotocol) == offered.end()) {
      std::lock_guard<std::mutex> lock(mutex);
      ++counts.clients_refused;
      con->set_body(std::string("this server speaks the WebSocket subprotocol ") + kSubprotocol + " only\n");
      return false;
    }
    con->select_subprotocol(kSubprotocol, ec);
    return !ec;
  }

  void on_open(Hdl hdl) {
    std::error_code ec;
    auto con = ws.get_con_from_hdl(hdl, ec);
    if (ec) return;
    auto c = std::make_shared<ServerClient>(options.queue);
    c->hdl = hdl;
    c->remote = con->get_remote_endpoint();
    std::lock_guard<std::mutex> lock(mutex);
    c->id = next_client++;
    ++counts.clients_connected;
    clients[hdl] = c;
    c->queue.push_control(server_info_json(options.name, capabilities(), options.metadata, session_id));
    std::vector<std::pair<ChannelId, Channel>> list(channels.begin(), channels.end());
    c->queue.push_control(advertise_json(list));
    schedule_pump(c);
  }

  void on_close(Hdl hdl) {
    std::lock_guard<std::mutex> lock(mutex);
    const auto it = clients.find(hdl);
    if (it == clients.end()) return;
    counts.dropped += it->second->queue.dropped();
    if (it->second->retry) it->second->retry->cancel();
    clients.erase(it);
  }

  // Under mutex.
  void refuse(const std::shared_ptr<ServerClient>& c, const std::string& message) {
    ++counts.bad_requests;
    queue_control(c, status_json(StatusLevel::kError, message));
  }

  void on_message(Hdl hdl, WsServer::message_ptr message) {
    std::lock_guard<std::mutex> lock(mutex);
    const auto it = clients.find(hdl);
    if (it == clients.end()) return;
    const auto c = it->second;
    if (message->get_opcode() != websocketpp::frame::opcode::text) {
      refuse(c, "binary client messages (client publishing, service calls) are not supported by this server");
      return;
    }
    const ClientRequest request = parse_client_request(message->get_payload());
    std::visit([&](const auto& r) { handle(c, r); }, request);
  }

  // The handlers run under mutex on the network thread.
  void handle(const std::shared_ptr<ServerClient>& c, const RequestError& r) { refuse(c, r.message); }

  void handle(const std::shared_ptr<ServerClient>& c, const SubscribeRequest& r) {
    for (const auto& [sid, cid] : r.subscriptions) {
      if (!channels.count(cid)) {
        refuse(c, "subscribe: no channel " + std::to_string(cid));
      } else if (c->subscriptions.count(sid)) {
        refuse(c, "subscribe: subscription id " + std::to_string(sid) + " is already in use");
      } else if (c->by_channel.count(cid)) {
        refuse(c, "subscribe: channel " + std::to_string(cid) + " is already subscribed (subscription " +
                      std::to_string(c->by_channel[cid]) + ")");
      } else {
        c->subscriptions[sid] = cid;
        c->by_channel[cid] = sid;
      }
    }
  }

  void handle(const std::shared_ptr<ServerClient>& c, const UnsubscribeRequest& r) {
    for (const SubscriptionId sid : r.subscription_ids) {
      const auto s = c->subscriptions.find(sid);
      if (s == c->subscriptions.end()) {
        refuse(c, "unsubscribe: no subscription " + std::to_string(sid));
        continue;
      }
      c->by_channel.erase(s->second);
      c->subscriptions.erase(s);
    }
  }

  void handle(const std::shared_ptr<ServerClient>& c, const GetParametersRequest& r) {
    if (!offers_parameters()) return refuse(c, "getParameters: this server has no parameters capability");
    auto names = r.names;
    auto id = r.id;
    queue_parameter_job(c, [this, names, id] { return parameter_values_json(options.parameters.get(names), id); });
  }

  void handle(const std::shared_ptr<ServerClient>& c, const SetParametersRequest& r) {
    if (!offers_parameters()) return refuse(c, "setParameters: this server has no parameters capability");
    for (const auto& p : r.parameters) {
      if (std::holds_alternative<std::monostate>(p.value)) {
        return refuse(c, "setParameters: '" + p.name + "' has no value (glassfuse parameters cannot be unset)");
      }
    }
    auto parameters = r.parameters;
    auto id = r.id;
    queue_parameter_job(c, [this, parameters, id] {
      const auto values = options.parameters.set(parameters);
      return id ? parameter_values_json(values, id) : std::string();
    });
  }

  void handle(const std::shared_ptr<ServerClient>& c, const SubscribeParameterUpdatesRequest& r) {
    if (!offers_parameters() || !options.parameters_subscribe) {
      return refuse(c, "subscribeParameterUpdates: this server has no parametersSubscribe capability");
    }
    if (r.names.empty()) c->parameters_all = true;
    c->parameter_names.insert(r.names.begin(), r.names.end());
  }

  void handle(const std::shared_ptr<ServerClient>& c, const UnsubscribeParameterUpdatesRequest& r) {
    if (!offers_parameters() || !options.parameters_subscribe) {
      return refuse(c, "unsubscribeParameterUpdates: this server has no parametersSubscribe capability");
    }
    if (r.names.empty()) {
      c->parameters_all = false;
      c->parameter_names.clear();
    }
    for (const auto& n : r.names) c->parameter_names.erase(n);
  }

  // Under mutex: the work runs on the parameter thread; its reply (or its refusal) goes back to the
  // client that asked, if it is still there.
  void queue_parameter_job(const std::shared_ptr<ServerClient>& c, std::function<std::string()> work) {
    std::weak_ptr<ServerClient> weak = c;
    std::lock_guard<std::mutex> jobs_lock(parameter_mutex);
    if (parameter_jobs.size() >= kServerMaxParameterJobs) {
      return refuse(c, "parameter requests arrive faster than the node answers: refused");
    }
    parameter_jobs.push_back([this, weak, work = std::move(work)] {
      std::string reply;
      bool failed = false;
      try {
        reply = work();
      } catch (const std::exception& e) {
        reply = status_json(StatusLevel::kError, e.what());
        failed = true;
      }
      std::lock_guard<std::mutex> lock(mutex);
      if (failed) ++counts.bad_requests;
      auto s = weak.lock();
      if (s && !reply.empty()) queue_control(s, std::move(reply));
    });
    parameter_cv.notify_one();
  }

  void parameter_loop() {
    for (;;) {
      std::function<void()> job;
      {
        std::unique_lock<std::mutex> lock(parameter_mutex);
        parameter_cv.wait(lock, [this] { return parameter_stopping || !parameter_jobs.empty(); });
        if (parameter_stopping) return;
        job = std::move(parameter_jobs.front());
        parameter_jobs.pop_front();
      }
      job();
    }
  }
};

Server::Server(ServerOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {
  auto& ws = impl_->ws;
  Impl* impl = impl_.get();
  ws.clear_access_channels(websocketpp::log::alevel::all);
  ws.clear_error_channels(websocketpp::log::elevel::all);
  std::error_code ec;
  ws.init_asio(ec);
  if (ec) throw ServerError("WebSocket server: " + ec.message());
  ws.set_reuse_addr(true);
  ws.set_max_message_size(kServerMaxClientMessage);
  // No Nagle: a frame's last partial TCP segment would otherwise wait for the client's ACK of the
  // ones before it (a delayed ACK: up to 40 ms on Linux), a viewer wants it now.
  ws.set_socket_init_handler([](Hdl, asio::ip::tcp::socket& s) {
    std::error_code ignored;  // a socket that refuses the option is served as it is
    s.set_option(asio::ip::tcp::no_delay(true), ignored);
  });
  ws.set_validate_handler([impl](Hdl h) { return impl->validate(h); });
  ws.set_open_handler([impl](Hdl h) { impl->on_open(h); });
  ws.set_close_handler([impl](Hdl h) { impl->on_close(h); });
  ws.set_fail_handler([impl](Hdl h) { impl->on_close(h); });
  ws.set_message_handler([impl](Hdl h, WsServer::message_ptr m) { impl->on_message(h, m); });

  const auto address = asio::ip::make_address(impl->options.address, ec);
  if (ec) throw ServerError("--address '" + impl->options.address + "' is not an IP address");
  ws.listen(asio::ip::tcp::endpoint(address, impl->options.port), ec);
  if (ec) {
    throw ServerError("cannot listen on " + impl->options.address + ":" + std::to_string(impl->options.port) + ": " +
                      ec.message());
  }
  ws.start_accept(ec);
  if (ec) throw ServerError("cannot accept connections: " + ec.message());
  impl->bound_port = ws.get_local_endpoint(ec).port();
  impl->session_id = std::to_string(std::chrono::system_clock::now().time_since_epoch().count());
  impl->parameter_thread = std::thread([impl] { impl->parameter_loop(); });
  impl->io_thread = std::thread([impl] {
    // A handler's exception would end the thread (and the process with it): log it and go on.
    for (;;) {
      try {
        impl->ws.run();
        break;
      } catch (const std::exception& e) {
        std::fprintf(stderr, "foxglove server: %s\n", e.what());
      }
    }
    impl->io_done = true;
  });
}

Server::~Server() {
  Impl* impl = impl_.get();
  {
    std::lock_guard<std::mutex> lock(impl->parameter_mutex);
    impl->parameter_stopping = true;
  }
  impl->parameter_cv.notify_all();
  impl->parameter_thread.join();
  asio::post(impl->ws.get_io_service(), [impl] {
    std::error_code ec;
    impl->ws.stop_listening(ec);
    std::vector<Hdl> open;
    {
      std::lock_guard<std::mutex> lock(impl->mutex);
      for (const auto& [hdl, c] : impl->clients) {
        open.push_back(hdl);
        if (c->retry) c->retry->cancel();
      }
    }
    for (const auto& h : open) impl->ws.close(h, websocketpp::close::status::going_away, "server stopping", ec);
  });
  // A clean close takes one round trip per client; a client that never reads does not answer, so
  // stop the loop after a bounded wait.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (!impl->io_done && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  impl->ws.stop();
  impl->io_thread.join();
}

uint16_t Server::port() const { return impl_->bound_port; }

ChannelId Server::add_channel(const Channel& channel) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  const ChannelId id = impl_->next_channel++;
  impl_->channels[id] = channel;
  const std::string text = advertise_json({{id, channel}});
  for (const auto& [hdl, c] : impl_->clients) impl_->queue_control(c, text);
  return id;
}

void Server::remove_channel(ChannelId id) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  if (!impl_->channels.erase(id)) return;
  const std::string text = unadvertise_json({id});
  for (const auto& [hdl, c] : impl_->clients) {
    const auto s = c->by_channel.find(id);
    if (s != c->by_channel.end()) {
      c->subscriptions.erase(s->second);
      c->by_channel.erase(s);
    }
    impl_->queue_control(c, text);
  }
}

bool Server::has_subscribers(ChannelId channel) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  for (const auto& [hdl, c] : impl_->clients) {
    if (c->by_channel.count(channel)) return true;
  }
  return false;
}

void Server::publish(ChannelId channel, uint64_t log_time_ns, const uint8_t* data, size_t size) {
  // The frames are built outside the lock (a copy of the payload each), so the network thread is
  // not held up by the copies.
  std::vector<std::pair<std::weak_ptr<ServerClient>, SubscriptionId>> targets;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    for (const auto& [hdl, c] : impl_->clients) {
      const auto s = c->by_channel.find(channel);
      if (s != c->by_channel.end()) targets.emplace_back(c, s->second);
    }
  }
  if (targets.empty()) return;
  std::vector<std::shared_ptr<const std::string>> frames;
  frames.reserve(targets.size());
  for (const auto& t : targets) {
    frames.push_back(std::make_shared<const std::string>(message_data_frame(t.second, log_time_ns, data, size)));
  }
  std::lock_guard<std::mutex> lock(impl_->mutex);
  for (size_t i = 0; i < targets.size(); ++i) {
    auto c = targets[i].first.lock();
    // Unsubscribed meanwhile (or subscribed again under another id): the frame is not theirs any more.
    if (!c) continue;
    const auto s = c->by_channel.find(channel);
    if (s == c->by_channel.end() || s->second != targets[i].second) continue;
    if (c->queue.push_data(std::move(frames[i])) > 0 && !c->warned_drop) {
      c->warned_drop = true;
      c->queue.push_control(status_json(StatusLevel::kWarning,
                                        "this connection reads slower than the server publishes: the oldest "
                                        "messages are dropped (counted per client)"));
    }
    impl_->schedule_pump(c);
  }
}

void Server::publish_parameter_values(const std::vector<Parameter>& parameters) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  for (const auto& [hdl, c] : impl_->clients) {
    std::vector<Parameter> wanted;
    for (const auto& p : parameters) {
      if (c->parameters_all || c->parameter_names.count(p.name)) wanted.push_back(p);
    }
    if (!wanted.empty()) impl_->queue_control(c, parameter_values_json(wanted, std::nullopt));
  }
}

std::vector<ClientStats> Server::clients() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  std::vector<ClientStats> out;
  for (const auto& [hdl, c] : impl_->clients) {
    out.push_back({c->id, c->remote, c->subscriptions.size(), c->sent, c->queue.dropped(), c->queue.data_bytes()});
  }
  std::sort(out.begin(), out.end(), [](const ClientStats& a, const ClientStats& b) { return a.id < b.id; });
  return out;
}

ServerTotals Server::totals() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  ServerTotals t = impl_->counts;
  for (const auto& [hdl, c] : impl_->clients) t.dropped += c->queue.dropped();
  return t;
}

}  // namespace glassfuse::foxglove
