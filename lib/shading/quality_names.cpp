// Names of the shading quality settings (include/facet/quality.hpp).
#include "facet/quality.hpp"
#include "shading/quality_text.hpp"

namespace facet {

namespace {

struct NamedLevel {
  const char* name;
  ShadingQuality quality;
};

constexpr NamedLevel kLevels[] = {
    {"exact", kQualityExact}, {"standard", kQualityStandard}, {"fast", kQualityFast}, {"fastest", kQualityFastest},
    {"coarse", kQualityCoarse}};

}  // namespace

const char* to_string(SpecularPow p) {
  switch (p) {
    case SpecularPow::exact: return "exact";
    case SpecularPow::polynomial: return "polynomial";
    case SpecularPow::fast: return "fast";
  }
  return "?";
}

const char* to_string(InvSqrt r) {
  switch (r) {
    case InvSqrt::exact: return "exact";
    case InvSqrt::newton: return "newton";
    case InvSqrt::estimate: return "estimate";
  }
  return "?";
}

const char* to_string(Recip r) {
  switch (r) {
    case Recip::exact: return "exact";
    case Recip::estimate: return "estimate";
  }
  return "?";
}

const char* to_string(ShadingRate r) {
  switch (r) {
    case ShadingRate::per_pixel: return "per_pixel";
    case ShadingRate::coarse: return "coarse";
  }
  return "?";
}

StatusMessage& append_quality_name(StatusMessage& m, const ShadingQuality& q) {
  for (const NamedLevel& l : kLevels)
    if (l.quality == q) return m.append(l.name);
  m.append(to_string(q.pow)).append('/').append(to_string(q.inv_sqrt));
  if (q.recip != Recip::exact) m.append('/').append(to_string(q.recip));
  if (q.rate != ShadingRate::per_pixel) m.append('/').append(to_string(q.rate));
  return m;
}

std::string to_string(const ShadingQuality& q) {
  StatusMessage name;
  return std::string(append_quality_name(name, q).view());
}

std::optional<ShadingQuality> parse_quality(std::string_view name) {
  for (const NamedLevel& l : kLevels)
    if (name == l.name) return l.quality;
  const std::size_t slash = name.find('/');
  if (slash == std::string_view::npos) return std::nullopt;
  const std::string_view p = name.substr(0, slash), r = name.substr(slash + 1);
  ShadingQuality q;
  int found = 0;
  for (SpecularPow m : {SpecularPow::exact, SpecularPow::polynomial, SpecularPow::fast})
    if (p == to_string(m)) q.pow = m, ++found;
  for (InvSqrt m : {InvSqrt::exact, InvSqrt::newton, InvSqrt::estimate})
    if (r == to_string(m)) q.inv_sqrt = m, ++found;
  if (found != 2) return std::nullopt;
  return q;
}

}  // namespace facet
