#include "tools/offline/hand_labels.hpp"

#include <algorithm>
#include <cstdio>

#include "common/config/config_reader.hpp"

namespace farsight::offline {
namespace {

bool readRange(const runtime::ConfigReader& item, const std::string& key, double& lo, double& hi) {
  std::vector<double> range;
  if (!item.read(key, range)) {
    item.fail(key, "required: [min, max]");
    return false;
  }
  if (range.size() != 2 || !(range[0] <= range[1])) {
    item.fail(key, "expected [min, max] with min <= max");
    return false;
  }
  lo = range[0];
  hi = range[1];
  return true;
}

}  // namespace

bool LabelRegion::contains(const learn::SampleOrigin& o) const {
  if (o.x_m < x_min_m || o.x_m > x_max_m || o.y_m < y_min_m || o.y_m > y_max_m) return false;
  return !stamps_s || (o.stamp_s >= stamps_s->first && o.stamp_s <= stamps_s->second);
}

Result<std::vector<LabelRegion>> readLabelRegions(const std::string& path, const std::vector<std::string>& class_names) {
  auto config = runtime::ConfigReader::fromFile(path);
  if (!config) return config.error();
  std::vector<LabelRegion> regions;
  const auto items = config->items("labels");
  if (items.empty()) config->fail("labels", "a list of regions is required");
  for (const auto& item : items) {
    LabelRegion r;
    std::string name;
    if (!item.read("class", name)) {
      item.fail("class", "required");
    } else if (const auto it = std::find(class_names.begin(), class_names.end(), name); it == class_names.end()) {
      std::string known;
      for (const auto& c : class_names) known += (known.empty() ? "" : ", ") + c;
      item.fail("class", "unknown class '" + name + "' (one of " + known + ")");
    } else {
      r.label = static_cast<int>(it - class_names.begin());
    }
    readRange(item, "x", r.x_min_m, r.x_max_m);
    readRange(item, "y", r.y_min_m, r.y_max_m);
    if (item.has("stamps")) {
      double first = 0.0, last = 0.0;
      if (readRange(item, "stamps", first, last)) r.stamps_s = std::make_pair(first, last);
    }
    regions.push_back(r);
  }
  if (Status s = config->finish(); !s) return s.error();
  return regions;
}

Result<learn::LabelledSet> applyHandLabels(const learn::LabelledSet& capture, const std::vector<LabelRegion>& regions,
                                           const std::string& tag) {
  learn::LabelledSet out;
  out.name = "hand:" + tag;
  out.feature_names = capture.feature_names;
  out.class_names = capture.class_names;
  for (std::size_t i = 0; i < capture.samples.size(); ++i) {
    const auto& s = capture.samples[i];
    if (!s.origin) {
      return makeError("sample " + std::to_string(i) + " of '" + capture.name +
                       "' has no origin: relabel a capture (farsight label --capture), not a simulator set");
    }
    const LabelRegion* match = nullptr;
    for (const auto& r : regions) {
      if (r.contains(*s.origin)) match = &r;  // the last region wins
    }
    if (!match) continue;
    learn::LabelledSample t = s;
    t.label = match->label;
    t.source = out.name;
    out.samples.push_back(std::move(t));
  }
  if (out.samples.empty()) {
    return makeError("no captured cell of '" + capture.name + "' lies in any labelled region (regions are in map, metres)");
  }
  return out;
}

std::string captureCsv(const learn::LabelledSet& capture) {
  std::string csv = "stamp_s,x_m,y_m,class";
  for (const auto& f : capture.feature_names) csv += "," + f;
  csv += "\n";
  char buf[64];
  for (const auto& s : capture.samples) {
    const learn::SampleOrigin o = s.origin.value_or(learn::SampleOrigin{});
    std::snprintf(buf, sizeof buf, "%.3f,%.2f,%.2f,", o.stamp_s, o.x_m, o.y_m);
    csv += buf;
    csv += capture.class_names[static_cast<std::size_t>(s.label)];
    for (double f : s.features) {
      std::snprintf(buf, sizeof buf, ",%.4g", f);
      csv += buf;
    }
    csv += "\n";
  }
  return csv;
}

}  // namespace farsight::offline
