#pragma once
// Versioned Protobuf files of models and labelled sets (DESIGN.md
// "Dependencies": model files, labelled-cell data sets). A file is one
// serialised message (proto/mlp_model.proto, proto/labelled_set.proto).
// Loading checks, in order: the file opens, it parses, its format_version is
// the one this build reads, and its sizes agree; each error says which.
// Thread safe (no shared state).
#include <cstdint>
#include <filesystem>
#include <string>

#include "common/core/result.hpp"
#include "common/learn/labelled_set.hpp"
#include "common/learn/mlp_model.hpp"
#include "common/learn/proto/labelled_set.pb.h"
#include "common/learn/proto/mlp_model.pb.h"

namespace farsight::learn {

inline constexpr std::uint32_t kMlpModelFormatVersion = 1;
inline constexpr std::uint32_t kLabelledSetFormatVersion = 1;

proto::MlpModel toProto(const MlpModel& model);
Result<MlpModel> fromProto(const proto::MlpModel& message);
proto::LabelledSet toProto(const LabelledSet& set);
Result<LabelledSet> fromProto(const proto::LabelledSet& message);

// Whole files. Save errors: invalid content, unwritable path.
Status saveMlpModel(const MlpModel& model, const std::filesystem::path& path);
Result<MlpModel> loadMlpModel(const std::filesystem::path& path);
Status saveLabelledSet(const LabelledSet& set, const std::filesystem::path& path);
Result<LabelledSet> loadLabelledSet(const std::filesystem::path& path);

// The same as bytes (for embedding in other messages or sending on the bus).
Result<std::string> serializeMlpModel(const MlpModel& model);
Result<MlpModel> parseMlpModel(const std::string& bytes);

}  // namespace farsight::learn
