// Opening FMUs: zips extracted safely to a private temporary directory, unpacked directories, file URIs.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/stat.h>
#include <utility>
#include <vector>

#include <zip.h>

#include "adas/core/error.h"
#include "adas/fmi/fmu_package.h"

namespace fs = std::filesystem;
using namespace adas::fmi;

namespace {

const char* valid_md = R"(<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="m" guid="{g}">
  <CoSimulation modelIdentifier="model_id"/>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" causality="input"><Real start="0"/></ScalarVariable>
  </ModelVariables>
</fmiModelDescription>
)";

/// One entry of a test zip: a file (content) or, with a trailing '/', a directory.
struct entry {
    std::string name;
    std::string content;
    zip_uint32_t unix_mode = 0; ///< 0: libzip's default attributes
};

void write_zip(const fs::path& file, const std::vector<entry>& entries)
{
    int err = 0;
    zip_t* z = zip_open(file.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &err);
    ASSERT_NE(z, nullptr) << "zip_open error " << err;
    for (const entry& e : entries) {
        zip_int64_t index;
        if (!e.name.empty() && e.name.back() == '/') {
            index = zip_dir_add(z, e.name.c_str(), ZIP_FL_ENC_UTF_8);
        } else {
            // The buffer must live until zip_close: the entries vector outlives it.
            zip_source_t* src = zip_source_buffer(z, e.content.data(), e.content.size(), 0);
            ASSERT_NE(src, nullptr);
            index = zip_file_add(z, e.name.c_str(), src, ZIP_FL_ENC_UTF_8 | ZIP_FL_OVERWRITE);
            if (index < 0) zip_source_free(src);
        }
        ASSERT_GE(index, 0) << "cannot add " << e.name << ": " << zip_strerror(z);
        if (e.unix_mode)
            zip_file_set_external_attributes(z, static_cast<zip_uint64_t>(index), 0, ZIP_OPSYS_UNIX, e.unix_mode << 16);
    }
    ASSERT_EQ(zip_close(z), 0) << zip_strerror(z);
}

void write_file(const fs::path& file, const std::string& content)
{
    fs::create_directories(file.parent_path());
    std::ofstream(file, std::ios::binary) << content;
}

std::string read_file(const fs::path& file)
{
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

unsigned mode_of(const fs::path& p) { return static_cast<unsigned>(fs::status(p).permissions()) & 0777u; }

/// Each test works in a private directory, and points TMPDIR at a private "tmp" inside it so that it can see
/// exactly which temporary directories the package creates and removes.
class FmuPackage : public ::testing::Test {
protected:
    void SetUp() override
    {
        std::string templ = (fs::temp_directory_path() / "adas-test-package-XXXXXX").string();
        ASSERT_NE(::mkdtemp(templ.data()), nullptr);
        dir_ = templ;
        tmp_ = dir_ / "tmp";
        fs::create_directory(tmp_);
        if (const char* old = std::getenv("TMPDIR")) old_tmpdir_ = old;
        ::setenv("TMPDIR", tmp_.c_str(), 1);
    }
    void TearDown() override
    {
        if (old_tmpdir_) ::setenv("TMPDIR", old_tmpdir_->c_str(), 1);
        else ::unsetenv("TMPDIR");
        std::error_code ec;
        fs::remove_all(dir_, ec);
    }
    /// What is left in the private TMPDIR.
    std::vector<fs::path> temp_entries() const
    {
        std::vector<fs::path> out;
        for (const auto& e : fs::directory_iterator(tmp_)) out.push_back(e.path());
        return out;
    }
    /// Expects open(path) to throw with every fragment in the message and to leave no temporary directory.
    void expect_open_error(const fs::path& path, std::initializer_list<std::string> fragments)
    {
        try {
            fmu_package::open(path);
            ADD_FAILURE() << "no error opening " << path;
        } catch (const adas::error& e) {
            const std::string msg = e.what();
            for (const auto& f : fragments) EXPECT_NE(msg.find(f), std::string::npos) << "message: " << msg << "\nmissing: " << f;
        }
        EXPECT_TRUE(temp_entries().empty()) << "a temporary directory was left behind";
    }

    fs::path dir_, tmp_;
    std::optional<std::string> old_tmpdir_;
};

} // namespace

TEST_F(FmuPackage, ExtractsAZipToAPrivateTemporaryDirectory)
{
    const fs::path fmu = dir_ / "model.fmu";
    write_zip(fmu, {{"modelDescription.xml", valid_md},
                    {"binaries/", ""},
                    {"binaries/linux64/model_id.so", "not really a library", 0777},
                    {"resources/data/table.csv", "t,v\n0,1\n"},
                    {"documentation/", ""}});
    fs::path root;
    {
        auto pkg = fmu_package::open(fmu);
        root = pkg->root();
        EXPECT_EQ(pkg->origin(), fmu);
        EXPECT_EQ(root.parent_path(), tmp_);
        EXPECT_EQ(root.filename().string().rfind("adas-fmu-", 0), 0u) << root;
        EXPECT_EQ(pkg->description().model_identifier, "model_id");
        EXPECT_EQ(pkg->description().source, (fmu / "modelDescription.xml").string());
        EXPECT_EQ(pkg->binary_path(), root / "binaries" / "linux64" / "model_id.so");
        EXPECT_EQ(read_file(pkg->binary_path()), "not really a library");
        EXPECT_EQ(read_file(root / "resources" / "data" / "table.csv"), "t,v\n0,1\n");
        EXPECT_TRUE(fs::is_directory(root / "documentation"));
        EXPECT_EQ(pkg->resource_uri(), "file://" + (root / "resources").string());
        // The archive's permissions are not applied.
        EXPECT_EQ(mode_of(pkg->binary_path()), 0644u);
        EXPECT_EQ(mode_of(root / "resources" / "data"), 0755u);
        EXPECT_EQ(temp_entries().size(), 1u);
    }
    EXPECT_FALSE(fs::exists(root)) << "the temporary directory outlived the package";
    EXPECT_TRUE(temp_entries().empty());
}

TEST_F(FmuPackage, RefusesEntriesEscapingTheDirectory)
{
    struct bad {
        const char* name;
        const char* reason;
    };
    const bad cases[] = {
        {"../evil.txt", "'..' path component"},
        {"resources/../../evil.txt", "'..' path component"},
        {"resources/..", "'..' path component"},
        {"/tmp/adas-evil.txt", "absolute path"},
        {"..\\evil.txt", "backslash"},
        {"C:/evil.txt", "drive letter"},
    };
    for (const bad& c : cases) {
        SCOPED_TRACE(c.name);
        const fs::path fmu = dir_ / "evil.fmu";
        // The good entry comes first: even it must not be written.
        write_zip(fmu, {{"modelDescription.xml", valid_md}, {c.name, "pwned"}});
        expect_open_error(fmu, {fmu.string(), "refusing archive entry '" + std::string(c.name) + "'", c.reason,
                                "nothing was extracted"});
        EXPECT_FALSE(fs::exists(dir_ / "evil.txt"));
        EXPECT_FALSE(fs::exists(tmp_ / "evil.txt"));
        EXPECT_FALSE(fs::exists("/tmp/adas-evil.txt"));

        // extract_zip into an existing directory writes nothing either.
        const fs::path dest = dir_ / "dest";
        fs::create_directory(dest);
        EXPECT_THROW(extract_zip(fmu, dest), adas::error);
        EXPECT_TRUE(fs::is_empty(dest));
        fs::remove_all(dest);
    }
}

TEST_F(FmuPackage, RefusesSymbolicLinksAndSpecialFiles)
{
    // A Unix zip tool stores a link as an entry whose mode says S_IFLNK and whose content is the target; a naive
    // extractor recreates the link (so that a later entry or the FMU itself writes through it onto the host).
    struct bad {
        zip_uint32_t mode;
        const char* content;
        const char* reason;
    };
    const fs::path target = dir_ / "outside.txt";
    write_file(target, "host file");
    const bad cases[] = {
        {0120777, "/etc/passwd", "symbolic link"},
        {0120777, "../../outside.txt", "symbolic link"},
        {0010644, "", "FIFO"},
        {0020644, "", "device file"},
    };
    for (const bad& c : cases) {
        SCOPED_TRACE(c.reason + std::string(" ") + c.content);
        const fs::path fmu = dir_ / "links.fmu";
        write_zip(fmu, {{"modelDescription.xml", valid_md}, {"resources/link", c.content, c.mode}});
        expect_open_error(fmu, {fmu.string(), "refusing archive entry 'resources/link'", c.reason,
                                "nothing was extracted"});
        const fs::path dest = dir_ / "dest";
        fs::create_directory(dest);
        EXPECT_THROW(extract_zip(fmu, dest), adas::error);
        EXPECT_TRUE(fs::is_empty(dest));
        fs::remove_all(dest);
    }
    EXPECT_EQ(read_file(target), "host file");
    // Regular files and directories with Unix modes are fine (libzip's own default attributes are too).
    const fs::path ok = dir_ / "ok.fmu";
    write_zip(ok, {{"modelDescription.xml", valid_md, 0100644}, {"resources/", "", 040755}, {"resources/a", "x", 0100600}});
    auto pkg = fmu_package::open(ok);
    EXPECT_EQ(read_file(pkg->root() / "resources" / "a"), "x");
    EXPECT_FALSE(fs::is_symlink(pkg->root() / "resources" / "a"));
}

TEST_F(FmuPackage, RequiresModelDescriptionInTheArchive)
{
    const fs::path fmu = dir_ / "empty.fmu";
    write_zip(fmu, {{"binaries/linux64/x.so", "x"}});
    expect_open_error(fmu, {fmu.string() + ": no modelDescription.xml in the archive (is this an FMU?)"});
}

TEST_F(FmuPackage, ReportsAnInvalidModelDescriptionWithItsLine)
{
    const fs::path fmu = dir_ / "bad.fmu";
    std::string md = valid_md;
    md.replace(md.find("fmiVersion=\"2.0\""), 16, "fmiVersion=\"1.0\"");
    write_zip(fmu, {{"modelDescription.xml", md}});
    expect_open_error(fmu, {(fmu / "modelDescription.xml").string() + ":2: fmiVersion='1.0'"});
}

TEST_F(FmuPackage, RefusesAFileThatIsNotAZip)
{
    const fs::path fmu = dir_ / "text.fmu";
    write_file(fmu, "this is not a zip archive, just text\n");
    expect_open_error(fmu, {fmu.string() + ": not a zip archive"});
}

TEST_F(FmuPackage, RefusesAMissingPath)
{
    const fs::path fmu = dir_ / "missing.fmu";
    expect_open_error(fmu, {fmu.string() + ": no such file or directory"});
}

TEST_F(FmuPackage, OpensAnUnpackedDirectoryInPlace)
{
    const fs::path unpacked = dir_ / "unpacked fmu";
    write_file(unpacked / "modelDescription.xml", valid_md);
    write_file(unpacked / "resources" / "x.txt", "x");
    {
        auto pkg = fmu_package::open(unpacked);
        EXPECT_EQ(pkg->root(), fs::canonical(unpacked));
        EXPECT_EQ(pkg->binary_path(), fs::canonical(unpacked) / "binaries" / "linux64" / "model_id.so");
        EXPECT_EQ(pkg->resource_uri(), file_uri(fs::canonical(unpacked) / "resources"));
        EXPECT_NE(pkg->resource_uri().find("unpacked%20fmu/resources"), std::string::npos) << pkg->resource_uri();
        EXPECT_TRUE(temp_entries().empty()) << "an unpacked FMU is used in place";
    }
    EXPECT_TRUE(fs::exists(unpacked / "modelDescription.xml")) << "the user's directory must not be removed";

    // Relative paths work too.
    const fs::path cwd = fs::current_path();
    fs::current_path(dir_);
    EXPECT_EQ(fmu_package::open("unpacked fmu")->root(), fs::canonical(unpacked));
    fs::current_path(cwd);
}

TEST_F(FmuPackage, RequiresModelDescriptionInADirectory)
{
    fs::create_directory(dir_ / "not_an_fmu");
    expect_open_error(dir_ / "not_an_fmu", {"no modelDescription.xml in the directory"});
}

TEST(FileUri, PercentEncodesAllButUnreservedCharacters)
{
    EXPECT_EQ(file_uri("/tmp/a b/100%/x"), "file:///tmp/a%20b/100%25/x");
    EXPECT_EQ(file_uri("/a-b_c.d~e/F9"), "file:///a-b_c.d~e/F9");
    EXPECT_EQ(file_uri("/x#y?z&w+v"), "file:///x%23y%3Fz%26w%2Bv");
    EXPECT_EQ(file_uri("/caf\xc3\xa9"), "file:///caf%C3%A9");
    // A relative path is made absolute: always three slashes.
    EXPECT_EQ(file_uri("rel").rfind("file:///", 0), 0u);
}
