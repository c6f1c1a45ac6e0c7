// The sign cascade's frames: the filter's inputs, and the exact frames built
// on first use.
#include "exact/oracle.hpp"

#include <algorithm>

namespace concur::detail {

sign_oracle::sign_oracle(const planar_data& data, bool filter, bool ladder, bool interval_stage)
    : data_(data), ladder_(ladder), interval_(interval_stage) {
  if (!filter) return;  // filter_ok_ stays false
  bool ok = true;
  CGAL::Protect_FPU_rounding<true> upward;
  const frame<interval>& fi = data_.interval_frame();
  for (int i = 0; i < 3; ++i) {
    filter_frame_.apex[i] = {filter_input(fi.apex[i].x, ok), filter_input(fi.apex[i].y, ok)};
    for (int sd = 0; sd < 2; ++sd)
      filter_frame_.dir[i][sd] = {filter_input(fi.dir[i][sd].x, ok), filter_input(fi.dir[i][sd].y, ok)};
  }
  filter_ok_ = ok;
}

bool sign_oracle::ladder_pays() const {
  if (ladder_pays_ < 0) {
    auto bits = [](const mpz_class& z) { return static_cast<long>(mpz_sizeinbase(z.get_mpz_t(), 2)); };
    long most = 0;
    for (int i = 0; i < 3; ++i) {
      for (const mpz_class& a : data_.apex(i)) most = std::max(most, bits(a));
      const sector_exact& se = data_.exact_sector(i);
      for (int c = 0; c < 2; ++c)
        most = std::max({most, bits(se.s[static_cast<std::size_t>(c)]),
                         bits(se.w[static_cast<std::size_t>(c)]) + bits(se.d) / 2});
    }
    ladder_pays_ = most > ladder_bits ? 1 : 0;
  }
  return ladder_pays_ == 1;
}

const frame<double_word>* sign_oracle::double_word_frame() const {
  if (!double_word_tried_) {
    double_word_tried_ = true;
    auto f = std::make_unique<frame<double_word>>();
    // From the balls when they are in range (the MPFR frame is then built
    // only for the signs the double words leave, if any).
    const frame<dw_ball>* balls = ball_source_ ? ball_source_(ball_context_) : nullptr;
    if ((balls && make_double_word_frame(*balls, *f)) || make_double_word_frame(*mp_frame(), *f))
      double_word_ = std::move(f);
  }
  return double_word_.get();
}

const frame<mp_interval>* sign_oracle::mp_frame() const {
  if (!mp_) {
    auto f = std::make_unique<frame<mp_interval>>();
    make_mp_frame(data_, *f);
    mp_ = std::move(f);
  }
  return mp_.get();
}

const frame<exact_int>& sign_oracle::rational_frame() const {
  if (!rational_frame_) {
    rational_frame_ = std::make_unique<frame<exact_int>>();
    frame<exact_int>& fr = *rational_frame_;
    for (int i = 0; i < 3; ++i) {
      const std::array<mpz_class, 2>& a = data_.apex(i);
      fr.apex[i] = {to_exact(a[0]), to_exact(a[1])};
      const sector_exact& se = data_.exact_sector(i);
      fr.dir[i][minus] = {to_exact(se.s[0] - se.w[0]), to_exact(se.s[1] - se.w[1])};  // D = 1: s -+ w
      fr.dir[i][plus] = {to_exact(se.s[0] + se.w[0]), to_exact(se.s[1] + se.w[1])};
    }
  }
  return *rational_frame_;
}

const frame<element>& sign_oracle::exact_frame() const {
  if (!exact_) {
    std::array<mpz_class, 3> d = {data_.exact_sector(0).d, data_.exact_sector(1).d, data_.exact_sector(2).d};
    exact_ = std::make_unique<exact_state>(d);
    const radicands* r = &exact_->rad;
    frame<element>& fr = exact_->fr;
    for (int i = 0; i < 3; ++i) {
      const std::array<mpz_class, 2>& a = data_.apex(i);
      const sector_exact& se = data_.exact_sector(i);
      fr.apex[i] = {element(r, to_exact(a[0])), element(r, to_exact(a[1]))};
      for (int sd = 0; sd < 2; ++sd) {
        vec2<element>& dir = fr.dir[i][sd];
        dir.x = element(r, to_exact(se.s[0]));
        dir.y = element(r, to_exact(se.s[1]));
        if (!se.exists) continue;
        const mpz_class wx = sd == plus ? se.w[0] : mpz_class(-se.w[0]);
        const mpz_class wy = sd == plus ? se.w[1] : mpz_class(-se.w[1]);
        if (se.d == 1) {  // rational directions: no root at all
          dir.x = element(r, to_exact(se.s[0] + wx));
          dir.y = element(r, to_exact(se.s[1] + wy));
          continue;
        }
        dir.x.set(1 << i, to_exact(wx));
        dir.y.set(1 << i, to_exact(wy));
      }
    }
  }
  return exact_->fr;
}

}  // namespace concur::detail
