#include <gtest/gtest.h>

#include <atomic>
#include <set>
#include <thread>

#include "adas/master/thread_pool.h"

using adas::master::worker_pool;

TEST(WorkerPool, RunsEveryTaskExactlyOnce)
{
    worker_pool pool(4, std::chrono::microseconds{10});
    EXPECT_EQ(pool.size(), 4u);
    for (int batch = 0; batch < 2000; ++batch) {
        const std::size_t n = 1 + batch % 13;
        std::vector<std::atomic<int>> hits(n);
        pool.run(n, [&](std::size_t i) { hits[i].fetch_add(1); });
        for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(hits[i].load(), 1) << "batch " << batch << " task " << i;
    }
}

TEST(WorkerPool, UsesSeveralThreadsForSlowTasks)
{
    worker_pool pool(2, std::chrono::microseconds{1000});
    std::mutex m;
    std::set<std::thread::id> ids;
    for (int batch = 0; batch < 20; ++batch)
        pool.run(4, [&](std::size_t) {
            std::this_thread::sleep_for(std::chrono::milliseconds{2});
            std::lock_guard<std::mutex> lock(m);
            ids.insert(std::this_thread::get_id());
        });
    EXPECT_EQ(ids.size(), 2u);
}

TEST(WorkerPool, SingleThreadRunsInline)
{
    worker_pool pool(1);
    EXPECT_EQ(pool.size(), 1u);
    std::thread::id id;
    pool.run(3, [&](std::size_t) { id = std::this_thread::get_id(); });
    EXPECT_EQ(id, std::this_thread::get_id());
}
