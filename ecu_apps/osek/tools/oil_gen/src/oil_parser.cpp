// OIL 2.5 syntax: OIL_VERSION, IMPLEMENTATION (skipped), CPU { objects }, attributes with nested braces,
// comments // and /* */. Errors name file, line and column.
#include <cctype>
#include <fstream>
#include <sstream>

#include "adas/core/error.h"
#include "adas/osek/oil.h"

namespace adas::osek {
namespace {

enum class tok { ident, number, string, punct, end };

struct token {
    tok kind = tok::end;
    std::string text;
    oil_location at;
};

class lexer {
public:
    lexer(const std::string& text, const std::string& path) : s_(text), path_(path) {}

    [[noreturn]] void fail(oil_location at, const std::string& msg) const
    {
        throw adas::error(path_ + ":" + std::to_string(at.line) + ":" + std::to_string(at.column) + ": error: " + msg);
    }

    token next()
    {
        skip();
        token t;
        t.at = {line_, col_};
        if (i_ >= s_.size()) return t;
        const char c = s_[i_];
        if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
            t.kind = tok::ident;
            while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_')) t.text += take();
        } else if (std::isdigit(static_cast<unsigned char>(c))) {
            t.kind = tok::number;
            while (i_ < s_.size() && std::isalnum(static_cast<unsigned char>(s_[i_]))) t.text += take();
        } else if (c == '"') {
            t.kind = tok::string;
            take();
            while (i_ < s_.size() && s_[i_] != '"') {
                if (s_[i_] == '\n') fail(t.at, "string not closed on its line");
                t.text += take();
            }
            if (i_ >= s_.size()) fail(t.at, "string not closed");
            take();
        } else if (std::string("={};:[],").find(c) != std::string::npos) {
            t.kind = tok::punct;
            t.text = take();
        } else {
            fail(t.at, std::string("unexpected character '") + c + "'");
        }
        return t;
    }

private:
    char take()
    {
        const char c = s_[i_++];
        if (c == '\n') {
            ++line_;
            col_ = 1;
        } else {
            ++col_;
        }
        return c;
    }
    void skip()
    {
        for (;;) {
            while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) take();
            if (s_.compare(i_, 2, "//") == 0) {
                while (i_ < s_.size() && s_[i_] != '\n') take();
            } else if (s_.compare(i_, 2, "/*") == 0) {
                const oil_location at{line_, col_};
                take();
                take();
                while (i_ < s_.size() && s_.compare(i_, 2, "*/") != 0) take();
                if (i_ >= s_.size()) fail(at, "comment not closed (missing */)");
                take();
                take();
            } else if (i_ < s_.size() && s_[i_] == '#') {
                fail({line_, col_}, "preprocessor directives (#include, #define) are not supported: write one file");
            } else {
                return;
            }
        }
    }

    const std::string& s_;
    std::string path_;
    std::size_t i_ = 0;
    int line_ = 1, col_ = 1;
};

class parser {
public:
    parser(const std::string& text, const std::string& path) : lex_(text, path) { advance(); }

    oil_file file(const std::string& path)
    {
        oil_file f;
        f.path = path;
        expect_ident("OIL_VERSION");
        expect("=");
        if (cur_.kind != tok::string) fail("expected the version string, e.g. OIL_VERSION = \"2.5\";");
        f.version = cur_.text;
        advance();
        optional_description();
        expect(";");
        bool have_cpu = false;
        while (cur_.kind != tok::end) {
            if (is("IMPLEMENTATION")) {
                advance();
                name();
                skip_block();
                expect(";");
            } else if (is("CPU")) {
                if (have_cpu) fail("a second CPU block: one OIL file configures one vECU");
                have_cpu = true;
                advance();
                f.cpu = name();
                expect("{");
                while (!is_punct("}")) {
                    if (cur_.kind == tok::end) fail("end of file inside the CPU block (missing '}')");
                    f.objects.push_back(object());
                }
                advance();
                optional_description();
                expect(";");
            } else {
                fail("expected IMPLEMENTATION or CPU, found '" + cur_.text + "'");
            }
        }
        if (!have_cpu) lex_.fail(cur_.at, "no CPU block");
        return f;
    }

private:
    oil_object object()
    {
        oil_object o;
        o.at = cur_.at;
        if (cur_.kind != tok::ident) fail("expected an object type (OS, TASK, ALARM, …), found '" + cur_.text + "'");
        o.type = cur_.text;
        advance();
        o.name = name();
        expect("{");
        o.attributes = attributes();
        optional_description();
        expect(";");
        return o;
    }

    // Attributes up to and including the closing brace.
    std::vector<oil_attribute> attributes()
    {
        std::vector<oil_attribute> out;
        while (!is_punct("}")) {
            if (cur_.kind == tok::end) fail("end of file inside braces (missing '}')");
            oil_attribute a;
            a.at = cur_.at;
            if (cur_.kind != tok::ident) fail("expected an attribute name, found '" + cur_.text + "'");
            a.name = cur_.text;
            advance();
            expect("=");
            if (cur_.kind == tok::ident || cur_.kind == tok::string) {
                a.value = cur_.text;
            } else if (cur_.kind == tok::number) {
                a.value = cur_.text;
                a.is_number = true;
            } else {
                fail("expected a value after '" + a.name + " =', found '" + cur_.text + "'");
            }
            advance();
            if (is_punct("{")) {
                advance();
                a.children = attributes();
            }
            optional_description();
            expect(";");
            out.push_back(std::move(a));
        }
        advance();
        return out;
    }

    void skip_block()
    {
        expect("{");
        int depth = 1;
        while (depth > 0) {
            if (cur_.kind == tok::end) fail("end of file inside the IMPLEMENTATION block (missing '}')");
            if (is_punct("{")) ++depth;
            if (is_punct("}")) --depth;
            advance();
        }
    }

    void optional_description()
    {
        if (!is_punct(":")) return;
        advance();
        if (cur_.kind != tok::string) fail("expected a description string after ':'");
        advance();
    }

    std::string name()
    {
        if (cur_.kind != tok::ident) fail("expected a name, found '" + cur_.text + "'");
        std::string n = cur_.text;
        advance();
        return n;
    }

    void expect(const char* p)
    {
        if (!is_punct(p)) fail(std::string("expected '") + p + "', found " + (cur_.kind == tok::end ? "end of file" : "'" + cur_.text + "'"));
        advance();
    }
    void expect_ident(const char* id)
    {
        if (!is(id)) fail(std::string("expected ") + id + ", found '" + cur_.text + "'");
        advance();
    }
    bool is(const char* id) const { return cur_.kind == tok::ident && cur_.text == id; }
    bool is_punct(const char* p) const { return cur_.kind == tok::punct && cur_.text == p; }
    void advance() { cur_ = lex_.next(); }
    [[noreturn]] void fail(const std::string& msg) const { lex_.fail(cur_.at, msg); }

    lexer lex_;
    token cur_;
};

} // namespace

oil_file parse_oil(const std::string& text, const std::string& path)
{
    parser p(text, path);
    return p.file(path);
}

oil_file parse_oil_file(const std::string& path)
{
    std::ifstream in(path);
    if (!in) throw adas::error(path + ": cannot read the OIL file (check the path)");
    std::stringstream ss;
    ss << in.rdbuf();
    return parse_oil(ss.str(), path);
}

} // namespace adas::osek
