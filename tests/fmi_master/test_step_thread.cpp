// The thread of an overlapped FMU: every posted job runs exactly once, on the same thread, not on the caller's;
// wait() returns only after it, with its exception; idle threads block instead of spinning for good.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "adas/master/step_thread.h"

using adas::master::step_thread;

TEST(StepThread, RunsEveryJobOnceOnItsOwnThread)
{
    int runs = 0;
    std::thread::id where;
    step_thread t([&] {
        ++runs; // wait() orders this with the reads below
        where = std::this_thread::get_id();
    });
    for (int k = 1; k <= 5000; ++k) {
        t.post();
        t.wait();
        ASSERT_EQ(runs, k);
        ASSERT_TRUE(t.done());
    }
    EXPECT_NE(where, std::this_thread::get_id());
}

TEST(StepThread, WaitReturnsOnlyWhenALongJobIsDone)
{
    std::atomic<bool> finished{false};
    step_thread t([&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(30));
        finished = true;
    });
    t.post();
    EXPECT_FALSE(t.done());
    t.wait();
    EXPECT_TRUE(finished);
    EXPECT_TRUE(t.done());
}

TEST(StepThread, AnExceptionReachesTheWaiterAndTheThreadGoesOn)
{
    int k = 0;
    step_thread t([&] {
        if (++k == 2) throw std::runtime_error("step 2 failed");
    });
    t.post();
    EXPECT_NO_THROW(t.wait());
    t.post();
    try {
        t.wait();
        FAIL() << "expected the job's exception";
    } catch (const std::runtime_error& e) {
        EXPECT_STREQ(e.what(), "step 2 failed");
    }
    t.post();
    EXPECT_NO_THROW(t.wait());
    EXPECT_EQ(k, 3);
}

TEST(StepThread, DestroyingWaitsForARunningJob)
{
    std::atomic<bool> finished{false};
    {
        step_thread t([&] {
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
            finished = true;
        });
        t.post();
    }
    EXPECT_TRUE(finished);
}
