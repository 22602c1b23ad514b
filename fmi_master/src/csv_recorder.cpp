#include "adas/master/csv_recorder.h"

#include <cerrno>
#include <charconv>
#include <cstring>

#include "adas/core/error.h"
#include "adas/master/execution.h"

namespace adas::master {

csv_recorder::csv_recorder(const std::filesystem::path& file, unsigned decimation, std::chrono::milliseconds flush_interval)
    : file_(file), decimation_(decimation ? decimation : 1), flush_interval_(flush_interval)
{
    out_ = std::fopen(file.c_str(), "w");
    if (!out_) throw error("cannot write " + file.string() + ": " + std::strerror(errno));
    // Our own buffer; flushed explicitly on the wall-clock interval.
    std::setvbuf(out_, nullptr, _IOFBF, 1 << 16);
}

csv_recorder::~csv_recorder()
{
    if (out_) std::fclose(out_);
}

void csv_recorder::started(const execution& ex)
{
    line_ = "time";
    for (const auto& p : ex.probes()) {
        line_ += ',';
        line_ += p.name;
    }
    line_ += '\n';
    std::fwrite(line_.data(), 1, line_.size(), out_);
    std::fflush(out_);
    last_flush_ = std::chrono::steady_clock::now();
    write_row(ex);
}

void csv_recorder::stepped(const execution& ex)
{
    if (ex.steps() % decimation_ == 0) write_row(ex);
}

void csv_recorder::write_row(const execution& ex)
{
    line_.clear();
    char buf[32];
    auto r = std::to_chars(buf, buf + sizeof buf, to_seconds(ex.time()));
    line_.append(buf, r.ptr);
    for (const auto& p : ex.probes()) {
        line_ += ',';
        ex.format(p, line_);
    }
    line_ += '\n';
    if (std::fwrite(line_.data(), 1, line_.size(), out_) != line_.size())
        throw error("writing " + file_.string() + " failed: " + std::strerror(errno) + " (disk full?)");
    ++rows_;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_flush_ >= flush_interval_) {
        if (std::fflush(out_) != 0) throw error("writing " + file_.string() + " failed: " + std::strerror(errno));
        last_flush_ = now;
    }
}

void csv_recorder::finished(const execution&, const std::string&)
{
    if (out_) {
        std::fflush(out_);
        std::fclose(out_);
        out_ = nullptr;
    }
}

} // namespace adas::master
