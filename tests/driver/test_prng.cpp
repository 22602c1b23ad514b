// The driver's own PRNG: reproducible from the seed, distinct for distinct seeds, uniform in [0, 1), normal with
// mean 0 and standard deviation 1.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "adas/driver/prng.h"

using adas::driver::prng;

TEST(Prng, SameSeedSameSequence)
{
    prng a(42), b(42);
    for (int k = 0; k < 1000; ++k) ASSERT_EQ(a.next(), b.next());
    a.reseed(42);
    prng c(42);
    for (int k = 0; k < 10; ++k) ASSERT_EQ(a.next(), c.next());
}

TEST(Prng, DifferentSeedsDiffer)
{
    std::set<std::uint64_t> first;
    for (std::uint64_t s = 0; s < 100; ++s) first.insert(prng(s).next());
    EXPECT_EQ(first.size(), 100u);
}

TEST(Prng, ZeroSeedIsAValidState)
{
    prng z(0);
    std::set<std::uint64_t> v;
    for (int k = 0; k < 100; ++k) v.insert(z.next());
    EXPECT_EQ(v.size(), 100u);
}

TEST(Prng, UniformAndNormalMoments)
{
    prng r(1);
    const int n = 200000;
    double su = 0, sn = 0, sn2 = 0;
    for (int k = 0; k < n; ++k) {
        const double u = r.uniform();
        ASSERT_GE(u, 0.0);
        ASSERT_LT(u, 1.0);
        su += u;
        const double z = r.normal();
        ASSERT_TRUE(std::isfinite(z));
        sn += z;
        sn2 += z * z;
    }
    EXPECT_NEAR(su / n, 0.5, 0.005);
    EXPECT_NEAR(sn / n, 0.0, 0.01);
    EXPECT_NEAR(std::sqrt(sn2 / n), 1.0, 0.01);
}
