#pragma once
/// An FMU on disk: a .fmu zip (extracted to a private temporary directory) or an unpacked directory.
#include <filesystem>
#include <memory>
#include <string>

#include "adas/fmi/model_description.h"

namespace adas::fmi {

/// An opened FMU: its files, its model description, where its binary and resources are.
class fmu_package {
public:
    /// Opens `path` (a .fmu file or a directory holding modelDescription.xml). A zip is extracted to a temporary
    /// directory removed when the package is destroyed; entries with absolute paths or `..` are refused.
    static std::shared_ptr<const fmu_package> open(const std::filesystem::path& path);
    ~fmu_package();
    fmu_package(const fmu_package&) = delete;
    fmu_package& operator=(const fmu_package&) = delete;

    const std::filesystem::path& origin() const { return origin_; }   ///< what the user named
    const std::filesystem::path& root() const { return root_; }       ///< the unpacked directory
    const model_description& description() const { return md_; }
    /// binaries/linux64/<modelIdentifier>.so
    std::filesystem::path binary_path() const;
    /// file:///…/resources (percent-encoded), what fmi2Instantiate gets as fmuResourceLocation.
    std::string resource_uri() const;

private:
    fmu_package() = default;
    std::filesystem::path origin_, root_;
    bool owns_root_ = false;
    model_description md_;
};

/// Extracts the zip at `zip` into the existing directory `dest`; throws adas::error on unsafe entries.
void extract_zip(const std::filesystem::path& zip, const std::filesystem::path& dest);

/// Percent-encodes an absolute path as a file:/// URI.
std::string file_uri(const std::filesystem::path& absolute);

} // namespace adas::fmi
