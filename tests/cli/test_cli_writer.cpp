// The CLI's writer thread (src/cli/ordered_writer.hpp), white-box: every frame
// pushed is written once, in the order pushed; no more than `capacity` frames
// ever wait; a write that fails stops the writing (nothing after it is
// written) and its error comes out of the next push or finish; destroying the
// writer with frames still waiting neither writes them nor hangs.
#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include "ordered_writer.hpp"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
extern "C" {
#include <cmocka.h>
}

namespace {

mvcli::FrameResult frame(size_t i) {
  mvcli::FrameResult r;
  r.index = i;
  r.kp2d.assign(300, static_cast<double>(i));  // something that moves
  return r;
}

void test_order_and_bound(void**) {
  constexpr size_t kFrames = 2000, kCapacity = 16;
  std::vector<size_t> written;
  std::atomic<size_t> pushed{0}, started{0};
  std::atomic<bool> over{false};
  {
    mvcli::OrderedWriter w(
        [&](mvcli::FrameResult& r) {
          const size_t s = ++started;
          if (pushed.load() > s + kCapacity) over = true;  // more waited than the bound
          if (r.kp2d.size() != 300 || r.kp2d[0] != static_cast<double>(r.index)) over = true;
          if (r.index % 97 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));  // a slow write
          written.push_back(r.index);
        },
        kCapacity);
    for (size_t i = 0; i < kFrames; ++i) {
      w.push(frame(i));
      ++pushed;
    }
    w.finish();
    assert_int_equal(written.size(), kFrames);  // finish returns once all are written
  }
  for (size_t i = 0; i < kFrames; ++i) assert_int_equal(written[i], i);
  assert_false(over.load());
}

void test_error_stops_and_comes_out(void**) {
  std::vector<size_t> written;
  mvcli::OrderedWriter w(
      [&](mvcli::FrameResult& r) {
        if (r.index == 5) throw std::runtime_error("disk full at 5");
        written.push_back(r.index);
      },
      4);
  bool thrown = false;
  try {
    for (size_t i = 0; i < 100; ++i) w.push(frame(i));  // blocks once 4 wait, so the error is seen here
    w.finish();
  } catch (const std::runtime_error& e) {
    thrown = std::string(e.what()) == "disk full at 5";
  }
  assert_true(thrown);
  assert_int_equal(written.size(), 5);
  for (size_t i = 0; i < written.size(); ++i) assert_int_equal(written[i], i);
  // And again from finish: the error stays.
  thrown = false;
  try {
    w.finish();
  } catch (const std::runtime_error&) {
    thrown = true;
  }
  assert_true(thrown);
}

void test_destroyed_with_frames_waiting(void**) {
  std::atomic<size_t> written{0};
  std::atomic<bool> entered{false}, release{false};
  std::thread releaser;
  {
    mvcli::OrderedWriter w(
        [&](mvcli::FrameResult&) {
          entered = true;
          while (!release) std::this_thread::sleep_for(std::chrono::milliseconds(1));
          ++written;
        },
        8);
    w.push(frame(0));
    while (!entered) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    for (size_t i = 1; i <= 8; ++i) w.push(frame(i));  // 8 wait behind the one being written
    // The write in progress ends well after the destructor has asked to stop
    // (200 ms: far longer than reaching it takes, even on a loaded machine).
    releaser = std::thread([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      release = true;
    });
  }  // an error on its way out: the frames still waiting are dropped
  releaser.join();
  assert_int_equal(written.load(), 1);
}

}  // namespace

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_order_and_bound),
      cmocka_unit_test(test_error_stops_and_comes_out),
      cmocka_unit_test(test_destroyed_with_frames_waiting),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
