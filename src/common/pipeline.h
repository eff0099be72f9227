#pragma once
// Work on items while another loop is still making them: the calling thread
// produces (a scan of the ledger) and hands each item to push(); batches of them
// are worked on by the other cores meanwhile, and by the calling thread too once
// finish() says production is over. Results come back in push order, so the output
// is the same for any number of threads, as with parallel_for.

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace proofline {

/// `work` is called once for every pushed item, on one of up to `threads` threads
/// (the calling thread is one of them, from finish() on); an item is released as
/// soon as it has been worked on, so only the items waiting hold memory. A Pipeline
/// is used by one producing thread. Result must be default-constructible.
template <typename Item, typename Result>
class Pipeline {
 public:
  using Work = std::function<Result(Item&)>;

  Pipeline(std::size_t threads, Work work, std::size_t batch = 64)
      : work_(std::move(work)), batch_(batch == 0 ? 1 : batch), current_(new Batch) {
    for (std::size_t t = 1; t < threads; ++t) workers_.emplace_back([this] { work_on_batches(); });
  }
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  /// Stops the workers after the batch each is on (when finish() was not reached,
  /// e.g. the producer threw) and joins them.
  ~Pipeline() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      closed_ = true;
      pending_.clear();
    }
    ready_.notify_all();
    join();
  }

  void push(Item item) {
    current_->items.push_back(std::move(item));
    if (current_->items.size() >= batch_) submit();
  }

  /// Works on what is left with the other threads, joins them, and returns every
  /// result in push order. When calls of `work` threw, rethrows the exception of
  /// the earliest pushed item that threw (after every item was worked on).
  std::vector<Result> finish() {
    if (!current_->items.empty()) submit();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      closed_ = true;
    }
    ready_.notify_all();
    work_on_batches();
    join();
    std::vector<Result> results;
    for (const std::unique_ptr<Batch>& batch : batches_) {
      for (const std::exception_ptr& failure : batch->failures) {
        if (failure) std::rethrow_exception(failure);
      }
    }
    for (std::unique_ptr<Batch>& batch : batches_) {
      for (Result& result : batch->results) results.push_back(std::move(result));
      batch.reset();
    }
    batches_.clear();
    return results;
  }

 private:
  struct Batch {
    std::vector<Item> items;
    std::vector<Result> results;
    std::vector<std::exception_ptr> failures;
  };

  void submit() {
    Batch* batch = current_.get();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      batches_.push_back(std::move(current_));
      pending_.push_back(batch);
    }
    ready_.notify_one();
    current_.reset(new Batch);
    current_->items.reserve(batch_);
  }

  void work_on_batches() {
    for (;;) {
      Batch* batch = nullptr;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        ready_.wait(lock, [this] { return closed_ || !pending_.empty(); });
        if (pending_.empty()) return;
        batch = pending_.front();
        pending_.pop_front();
      }
      batch->results.resize(batch->items.size());
      batch->failures.resize(batch->items.size());
      for (std::size_t i = 0; i < batch->items.size(); ++i) {
        try {
          batch->results[i] = work_(batch->items[i]);
        } catch (...) {
          batch->failures[i] = std::current_exception();
        }
      }
      std::vector<Item>().swap(batch->items);
    }
  }

  void join() {
    for (std::thread& worker : workers_) {
      if (worker.joinable()) worker.join();
    }
  }

  Work work_;
  std::size_t batch_;
  std::unique_ptr<Batch> current_;  // being filled by the producer
  std::mutex mutex_;
  std::condition_variable ready_;
  bool closed_ = false;                         // no batch will be submitted any more
  std::deque<std::unique_ptr<Batch>> batches_;  // every submitted batch, in push order
  std::deque<Batch*> pending_;                  // submitted, not yet taken by a thread
  std::vector<std::thread> workers_;
};

}  // namespace proofline
