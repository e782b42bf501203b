#pragma once
// A real Foxglove WebSocket client for the tests, on websocketpp's own client (127.0.0.1 only):
// records every text message (as JSON) and every binary one, and waits for them with a bound.
#include <websocketpp/client.hpp>
#include <websocketpp/config/asio_no_tls_client.hpp>

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "glassfuse/foxglove/protocol.hpp"

namespace glassfuse::test {

class FoxgloveTestClient {
 public:
  using Client = websocketpp::client<websocketpp::config::asio_client>;

  explicit FoxgloveTestClient(uint16_t port, bool offer_subprotocol = true) {
    client_.clear_access_channels(websocketpp::log::alevel::all);
    client_.clear_error_channels(websocketpp::log::elevel::all);
    client_.init_asio();
    client_.set_open_handler([this](websocketpp::connection_hdl) { set_state(opened_); });
    client_.set_fail_handler([this](websocketpp::connection_hdl) { set_state(failed_); });
    client_.set_close_handler([this](websocketpp::connection_hdl) { set_state(closed_); });
    client_.set_message_handler([this](websocketpp::connection_hdl, Client::message_ptr m) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (m->get_opcode() == websocketpp::frame::opcode::text) {
        texts_.push_back(nlohmann::json::parse(m->get_payload(), nullptr, false));
      } else {
        binaries_.push_back(m->get_payload());
      }
      cv_.notify_all();
    });
    std::error_code ec;
    auto con = client_.get_connection("ws://127.0.0.1:" + std::to_string(port) + "/", ec);
    if (ec) throw std::runtime_error("test client: " + ec.message());
    if (offer_subprotocol) con->add_subprotocol(foxglove::kSubprotocol);
    hdl_ = con->get_handle();
    client_.connect(con);
    thread_ = std::thread([this] { client_.run(); });
  }

  ~FoxgloveTestClient() {
    std::error_code ec;
    bool open = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      open = opened_ && !closed_;
    }
    if (open) {
      client_.close(hdl_, websocketpp::close::status::normal, "test done", ec);
      wait([this] { return closed_; }, std::chrono::seconds(2));
    }
    client_.stop();
    thread_.join();
  }

  bool wait_open(std::chrono::milliseconds timeout = std::chrono::seconds(5)) {
    return wait([this] { return opened_ || failed_; }, timeout) && opened_;
  }
  bool failed() {
    std::lock_guard<std::mutex> lock(mutex_);
    return failed_;
  }
  bool closed() {
    std::lock_guard<std::mutex> lock(mutex_);
    return closed_;
  }

  // Waits until `done` (called under the client's lock) holds; false after `timeout`.
  bool wait(const std::function<bool()>& done, std::chrono::milliseconds timeout = std::chrono::seconds(5)) {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, done);
  }
  // Text messages with this op received so far.
  std::vector<nlohmann::json> ops(const std::string& op) {
    std::lock_guard<std::mutex> lock(mutex_);
    return ops_locked(op);
  }
  std::vector<nlohmann::json> ops_locked(const std::string& op) const {
    std::vector<nlohmann::json> out;
    for (const auto& t : texts_) {
      if (t.is_object() && t.value("op", "") == op) out.push_back(t);
    }
    return out;
  }
  bool wait_op(const std::string& op, size_t count = 1, std::chrono::milliseconds timeout = std::chrono::seconds(5)) {
    return wait([&] { return ops_locked(op).size() >= count; }, timeout);
  }
  std::vector<std::string> binaries() {
    std::lock_guard<std::mutex> lock(mutex_);
    return binaries_;
  }
  size_t binary_count_locked() const { return binaries_.size(); }

  void send(const nlohmann::json& message) {
    std::error_code ec;
    client_.send(hdl_, message.dump(), websocketpp::frame::opcode::text, ec);
  }
  void send_text(const std::string& text) {
    std::error_code ec;
    client_.send(hdl_, text, websocketpp::frame::opcode::text, ec);
  }
  void send_binary(const std::string& bytes) {
    std::error_code ec;
    client_.send(hdl_, bytes, websocketpp::frame::opcode::binary, ec);
  }

 private:
  void set_state(bool& flag) {
    std::lock_guard<std::mutex> lock(mutex_);
    flag = true;
    cv_.notify_all();
  }

  Client client_;
  websocketpp::connection_hdl hdl_;
  std::thread thread_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool opened_ = false, failed_ = false, closed_ = false;
  std::vector<nlohmann::json> texts_;
  std::vector<std::string> binaries_;
};

}  // namespace glassfuse::test
