// CGAL CORE's reports (src/cgal_core_quiet.hpp), on CORE itself: its double
// filter's "possible zero divisor!" is counted and nothing is written; what
// CORE would end the process for throws instead.  This translation unit has
// its own copy of the quiet report, built from the same header as the
// library's, so it tests that header.
#include "cgal_core_quiet.hpp"  // first, as in src/polygon_cgal.cpp

#include <CGAL/CORE/Expr.h>
#include <gtest/gtest.h>
#include <gmpxx.h>

#include <cstdio>
#include <filesystem>

namespace {

CORE::Expr power_of_two(long e) {
  mpq_class q(1);
  if (e >= 0) mpq_mul_2exp(q.get_mpq_t(), q.get_mpq_t(), static_cast<mp_bitcnt_t>(e));
  else mpq_div_2exp(q.get_mpq_t(), q.get_mpq_t(), static_cast<mp_bitcnt_t>(-e));
  return CORE::Expr(CORE::BigRat(q.get_mpq_t()));
}

TEST(cgal_core, a_divisor_whose_double_is_zero_is_counted_and_divided_exactly) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "concur-cgal-core-test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path here = fs::current_path();
  fs::current_path(dir);  // where CORE would have written Core_Diagnostics
  const std::uint64_t before = concur::detail::cgal_core_filter_warning_count();
  // 2^-2000 is 0.0 as a double: the filter's divisor is zero, the divisor is not.
  const CORE::Expr q = power_of_two(10) / power_of_two(-2000);
  EXPECT_EQ(concur::detail::cgal_core_filter_warning_count(), before + 1);
  EXPECT_EQ(q.cmp(power_of_two(2010)), 0);  // exactly 2^2010
  EXPECT_EQ((q - power_of_two(2010) * power_of_two(0)).sign(), 0);
  fs::current_path(here);
  EXPECT_TRUE(fs::is_empty(dir)) << "CORE wrote into its working directory";
  fs::remove_all(dir);
}

TEST(cgal_core, a_true_division_by_zero_throws_instead_of_aborting) {
  const CORE::Expr zero = power_of_two(3) - power_of_two(2) - power_of_two(2);
  EXPECT_THROW(power_of_two(0) / zero, concur::detail::cgal_core_failure);
}

}  // namespace
