#include "takes.hpp"

#include <cmath>

#include "core/common/error.hpp"
#include "io/npz/npz.hpp"

namespace bench {

std::vector<Take> load_takes(const std::string& path) {
  using mvfit::Errc;
  const auto a = mvfit::io::read_npz(path);
  auto get = [&](const char* k) -> const mvfit::io::NpyArray& {
    auto it = a.find(k);
    if (it == a.end()) mvfit::fail(Errc::missing, path + ": no '" + k + "' array");
    return it->second;
  };
  const auto &names = get("names"), &fps = get("fps"), &off = get("offsets"), &pose = get("pose"),
             &trans = get("trans");
  const size_t T = names.strings.size();
  if (fps.data.size() != T || off.data.size() != T + 1 || pose.shape.size() != 2 || pose.shape[1] != 72 ||
      trans.shape.size() != 2 || trans.shape[1] != 3 || trans.shape[0] != pose.shape[0] ||
      off.data.back() != static_cast<double>(pose.shape[0]))
    mvfit::fail(Errc::shape, path + ": inconsistent take arrays");
  std::vector<Take> out(T);
  for (size_t t = 0; t < T; ++t) {
    Take& k = out[t];
    k.name = names.strings[t];
    k.fps = static_cast<int>(fps.data[t]);
    const size_t b = static_cast<size_t>(off.data[t]), e = static_cast<size_t>(off.data[t + 1]);
    if (e < b) mvfit::fail(Errc::shape, path + ": offsets decrease");
    for (size_t f = b; f < e; ++f) {
      std::array<double, 72> p;
      std::array<double, 3> x;
      for (int i = 0; i < 72; ++i) p[i] = pose.data[f * 72 + i];
      for (int i = 0; i < 3; ++i) x[i] = trans.data[f * 3 + i];
      for (double v : p)
        if (!std::isfinite(v)) mvfit::fail(Errc::nonfinite, path + ": NaN in 'pose'");
      k.pose.push_back(p);
      k.trans.push_back(x);
    }
  }
  return out;
}

Take resample(const Take& t, int step, int max_frames) {
  Take o;
  o.name = t.name;
  o.fps = t.fps / std::max(1, step);
  for (size_t f = 0; f < t.pose.size(); f += static_cast<size_t>(std::max(1, step))) {
    if (max_frames > 0 && static_cast<int>(o.pose.size()) >= max_frames) break;
    o.pose.push_back(t.pose[f]);
    o.trans.push_back(t.trans[f]);
  }
  return o;
}

}  // namespace bench
