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
    append(line_);
    flush();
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
    append(line_);
    ++rows_;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_flush_ >= flush_interval_) {
        flush();
        last_flush_ = now;
    }
}

void csv_recorder::append(const std::string& text)
{
    if (!out_) return; // cut after a failure: nothing more goes in
    if (std::fwrite(text.data(), 1, text.size(), out_) != text.size()) fail(errno);
    written_ += text.size();
    row_ends_.push_back(written_);
}

void csv_recorder::flush()
{
    if (!out_) return;
    if (std::fflush(out_) != 0) fail(errno);
    durable_ = written_;
    row_ends_.clear();
}

void csv_recorder::cut_to_complete_rows()
{
    if (!out_) return;
    std::fclose(out_); // may write a little more of the buffer; the cut below removes any partial row
    out_ = nullptr;
    // The file is written front to back, so every row that ends within its size is complete on disk.
    std::error_code ec;
    const std::uint64_t size = std::filesystem::file_size(file_, ec);
    if (ec) return;
    std::uint64_t keep = durable_;
    for (std::uint64_t end : row_ends_)
        if (end <= size) keep = end;
    if (size > keep) std::filesystem::resize_file(file_, keep, ec);
}

void csv_recorder::fail(int err)
{
    cut_to_complete_rows();
    throw error("writing " + file_.string() + " failed: " + std::strerror(err) +
                " (the disk is full or a file size limit was reached; the file keeps every complete row written "
                "before, make room or write elsewhere with --out)");
}

void csv_recorder::ending(const execution&) { flush(); }

void csv_recorder::finished(const execution&, const std::string&)
{
    if (!out_) return;
    if (std::fflush(out_) != 0) {
        cut_to_complete_rows(); // the run failed already (or ending() reported it): only keep the file clean
        return;
    }
    std::fclose(out_);
    out_ = nullptr;
}

} // namespace adas::master
