// The DDS-process skeleton's parts that need no DDS: the bounded hand-off and the worker's order.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <future>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "glassfuse/components/process_skeleton.hpp"

namespace glassfuse::test {
namespace {

using namespace std::chrono_literals;

TEST(ProcessSkeletonHandoff, CapacityOneIsNewestWinsAndBuffersCirculate) {
  Handoff<std::vector<int>> handoff(1);
  std::vector<int> in{1, 2, 3};
  EXPECT_FALSE(handoff.push(in));
  EXPECT_TRUE(in.empty());  // it got the ring's spent (empty) buffer back
  std::vector<int> newer{4};
  EXPECT_TRUE(handoff.push(newer));  // the waiting one gave way
  EXPECT_EQ(newer, (std::vector<int>{1, 2, 3}));  // and came back to the producer, to be reused
  std::vector<int> out;
  ASSERT_TRUE(handoff.pop(out));
  EXPECT_EQ(out, std::vector<int>{4});
  EXPECT_FALSE(handoff.pop(out));
  EXPECT_TRUE(handoff.empty());
}

TEST(ProcessSkeletonHandoff, FullQueueDropsTheOldestAndKeepsTheOrder) {
  Handoff<int> handoff(3);
  int dropped = 0;
  for (int i = 1; i <= 5; ++i) {
    int item = i;
    if (handoff.push(item)) ++dropped;
  }
  EXPECT_EQ(dropped, 2);
  EXPECT_EQ(handoff.size(), 3u);
  std::vector<int> taken;
  for (int out = 0; handoff.pop(out);) taken.push_back(out);
  EXPECT_EQ(taken, (std::vector<int>{3, 4, 5}));  // 1 and 2, the oldest, went
}

TEST(ProcessSkeletonWorker, RequestsAreServedBeforeTheInputAndDiagnosticsComeOnTime) {
  std::mutex m;
  std::vector<std::string> order;
  std::atomic<int> diagnostics{0};
  std::promise<void> gate_entered, gate_open;
  WorkerHooks<int> hooks;
  hooks.serve = [&](msg::ParameterRequest& r) {
    if (r.client_id() == "gate") {  // holds the worker busy while the test offers
      gate_entered.set_value();
      gate_open.get_future().wait();
    }
    std::lock_guard<std::mutex> lock(m);
    order.push_back("request " + r.client_id());
  };
  hooks.process = [&](int& input) {
    std::lock_guard<std::mutex> lock(m);
    order.push_back("input " + std::to_string(input));
  };
  hooks.diagnostics_period = [] { return std::chrono::steady_clock::duration(20ms); };
  hooks.diagnostics = [&] { ++diagnostics; };
  ProcessWorker<int> worker(std::move(hooks));
  msg::ParameterRequest gate;
  gate.client_id("gate");
  worker.request(std::move(gate));
  ASSERT_EQ(gate_entered.get_future().wait_for(5s), std::future_status::ready);
  // Offered while the worker is busy: the newer input replaces the waiting one, and the request
  // that came after both is still served before it.
  int input = 7;
  EXPECT_FALSE(worker.offer(input));
  int newer = 8;
  EXPECT_TRUE(worker.offer(newer));
  EXPECT_EQ(newer, 7);  // the dropped input came back to the producer
  msg::ParameterRequest r;
  r.client_id("a");
  worker.request(std::move(r));
  gate_open.set_value();
  const auto until = std::chrono::steady_clock::now() + 5s;
  while (diagnostics.load() < 3 && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(5ms);
  worker.stop();
  EXPECT_GE(diagnostics.load(), 3);  // idle, the worker still wakes for the diagnostics period
  std::lock_guard<std::mutex> lock(m);
  EXPECT_EQ(order, (std::vector<std::string>{"request gate", "request a", "input 8"}));
}

}  // namespace
}  // namespace glassfuse::test
