#pragma once
// A Foxglove WebSocket server (`foxglove.websocket.v1`) on websocketpp + standalone asio: channels
// advertised to every client, per-client subscriptions, binary Message Data, and the parameters
// capability mapped to callbacks. One network thread serves every client; publish() only copies
// into the subscribers' bounded queues (send_queue.hpp), so a slow or stalled client never slows
// the publishing thread or the other clients. A bad client message gets a status message back.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "glassfuse/foxglove/protocol.hpp"
#include "glassfuse/foxglove/send_queue.hpp"

namespace glassfuse::foxglove {

class ServerError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Called on the server's parameter thread (never the network thread: they may wait seconds for a
// node). Throw std::exception to refuse: its text goes to the client as an error status.
struct ParameterHandlers {
  std::function<std::vector<Parameter>(const std::vector<std::string>& names)> get;  // empty names: all
  std::function<std::vector<Parameter>(const std::vector<Parameter>& parameters)> set;  // returns the new values
};

struct ServerOptions {
  std::string address = "127.0.0.1";
  uint16_t port = 8765;  // 0: any free port (port() tells which)
  std::string name = "glassfuse";
  std::map<std::string, std::string> metadata;
  SendQueueLimits queue;
  // Bytes handed to the socket layer per client before the rest waits in the client's queue, where
  // the oldest can still be dropped.
  size_t socket_high_water = 1u << 20;
  ParameterHandlers parameters;          // both set: the `parameters` capability
  bool parameters_subscribe = false;     // the `parametersSubscribe` capability (publish_parameter_values)
};

struct ClientStats {
  uint64_t id = 0;            // in order of connection, from 1
  std::string remote;         // "127.0.0.1:53422"
  size_t subscriptions = 0;
  uint64_t sent = 0;          // messages handed to the socket
  uint64_t dropped = 0;       // messages dropped from its queue (slow client)
  size_t queued_bytes = 0;
};

struct ServerTotals {
  uint64_t clients_connected = 0;   // ever
  uint64_t clients_refused = 0;     // handshakes without the foxglove.websocket.v1 subprotocol
  uint64_t bad_requests = 0;        // answered with an error status
  uint64_t dropped = 0;             // over every client, those gone included
};

class Server {
 public:
  // Listens at once; throws ServerError if the address cannot be bound (in use, not local).
  explicit Server(ServerOptions options);
  ~Server();  // closes every connection (going away) and joins its threads
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  uint16_t port() const;

  // Any thread. Advertised to the connected clients now and to every later one on connection.
  ChannelId add_channel(const Channel& channel);
  void remove_channel(ChannelId id);  // unadvertised; its subscriptions end

  // Any thread; never waits for a client. Copies the payload into each subscriber's queue.
  void publish(ChannelId channel, uint64_t log_time_ns, const uint8_t* data, size_t size);
  bool has_subscribers(ChannelId channel) const;  // to skip encoding what nobody watches

  // Parameter values changed elsewhere: sent to the clients subscribed to their names.
  void publish_parameter_values(const std::vector<Parameter>& parameters);

  std::vector<ClientStats> clients() const;
  ServerTotals totals() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace glassfuse::foxglove
