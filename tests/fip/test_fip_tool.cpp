// The tool stub library driven by a fake adapter: the whole lifecycle, variable resolution, errors turned into
// FMI statuses, logging, FMU state, bad commands, EOF, and the options of a tool executable.
#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <sstream>
#include <thread>

#include "adas/fip/frame.h"
#include "adas/fip/protocol.h"
#include "adas/fip/tool.h"
#include "adas/fip/transport.h"

using namespace adas::fip;
using namespace std::chrono_literals;

namespace {

/// A small tool: y = k·(a + b); counts steps; a = 13 throws; h > 1 s is discarded; h = 99 s is fatal.
class adder_tool : public tool {
public:
    adder_tool() : tool("adder") {}

    void declare(variables& v) override
    {
        v.bind("a", a).input().unit("m");
        v.bind("b", b).input();
        v.bind("k", k).parameter().description("gain");
        v.bind("enabled", enabled).parameter();
        v.bind("label", label).parameter();
        v.bind("y", y).output();
        v.bind("steps", steps).output();
        v.bind("positive", positive).output();
        v.bind("text", text).output();
        v.bind_real("twice_y", [this] { return 2 * y; }); // read-only
        v.bind_integer("offset", [this] { return offset; }, [this](std::int32_t o) { offset = o; });
        v.bind("b_alias", b).on_set([this] { ++alias_writes; });
    }
    void instantiate(const instance_info& info) override { instance = info; }
    void setup(adas::sim_time start, std::optional<adas::sim_time> stop) override
    {
        start_time = start;
        stop_time = stop;
    }
    void enter_initialization() override { log_info("entering initialization"); }
    void exit_initialization() override { y = k * (a + b); }
    void step(adas::sim_time t, adas::sim_duration h) override
    {
        if (a == 13) throw std::runtime_error("unlucky input a = 13");
        if (h > std::chrono::seconds(1) && h != std::chrono::seconds(99)) throw discard_error("h too large");
        if (h == std::chrono::seconds(99)) throw fatal_error("the world ended");
        last_t = t;
        last_h = h;
        ++steps;
        y = enabled ? k * (a + b) + offset : 0;
        positive = y > 0;
        text = label + std::to_string(steps);
        if (a < 0) log_warning("a is negative");
    }
    void terminate() override { terminated = true; }
    void reset() override
    {
        a = b = y = 0;
        steps = 0;
    }
    std::any save_state() override { return std::make_tuple(a, b, y, steps); }
    void restore_state(const std::any& s) override { std::tie(a, b, y, steps) = std::any_cast<std::tuple<double, double, double, std::int32_t>>(s); }

    double a = 0, b = 0, y = 0;
    std::int32_t k = 2, steps = 0, offset = 0;
    bool enabled = true, positive = false, terminated = false;
    std::string label = "n=", text;
    int alias_writes = 0;
    instance_info instance;
    adas::sim_time start_time{}, last_t{};
    std::optional<adas::sim_time> stop_time;
    adas::sim_duration last_h{};
};

/// A tool with no state support and nothing but a step.
class minimal_tool : public tool {
public:
    minimal_tool() : tool("minimal") {}
    void declare(variables& v) override { v.bind("x", x).output(); }
    void step(adas::sim_time, adas::sim_duration) override { x += 1; }
    double x = 0;
};

const std::string adder_variables =
    "r0i:a,r1i:b,i2p:k,b3p:enabled,s4p:label,r5o:y,i6o:steps,b7o:positive,s8o:text,r9l:twice_y,i10l:offset,r1i:b_alias";

/// The adapter side: a connection to the stub running serve_connection on a thread.
class fake_adapter {
public:
    explicit fake_adapter(tool& t, std::optional<std::string> secret = std::nullopt) : secret_(std::move(secret))
    {
        auto [mine, theirs] = connection_pair();
        conn_ = std::move(mine);
        tool_conn_ = std::move(theirs);
        thread_ = std::thread([this, &t] {
            try {
                serve_connection(t, tool_conn_, secret_);
                result_ = "returned";
            } catch (const std::exception& e) {
                result_ = std::string("threw: ") + e.what();
            }
        });
    }
    ~fake_adapter()
    {
        conn_.close();
        if (thread_.joinable()) thread_.join();
    }

    /// Sends one command and returns its answer; log frames before it go to logs.
    std::string call(const std::string& command)
    {
        conn_.send_frame(command);
        for (;;) {
            std::string reply = conn_.receive_frame(2000ms);
            if (reply.starts_with("l")) logs.push_back(reply);
            else return reply;
        }
    }

    /// Waits for the stub's thread to end and says how it ended.
    std::string finish()
    {
        thread_.join();
        return result_;
    }

    connection& conn() { return conn_; }
    std::vector<std::string> logs;

private:
    std::optional<std::string> secret_;
    connection conn_, tool_conn_;
    std::thread thread_;
    std::string result_;
};

void instantiate(fake_adapter& f, const std::string& vars = adder_variables)
{
    ASSERT_EQ(f.call("chello2"), "ahello2,adder");
    ASSERT_EQ(f.call("cinstadder1;{guid};file%3A///tmp/fmu/resources;0;" + vars), "ainst");
}

void initialize(fake_adapter& f)
{
    instantiate(f);
    ASSERT_EQ(f.call("csetup0,0,0.1,1,10"), "asetup");
    ASSERT_EQ(f.call("center"), "aenter");
    ASSERT_EQ(f.call("cexit"), "aexit;r5=0;i6=0;b7=0;s8=");
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

} // namespace

TEST(FipTool, WholeLifecycle)
{
    adder_tool t;
    fake_adapter f(t);
    instantiate(f);
    EXPECT_EQ(t.instance.instance_name, "adder1");
    EXPECT_EQ(t.instance.guid, "{guid}");
    EXPECT_EQ(t.instance.resource_uri, "file:///tmp/fmu/resources");
    EXPECT_EQ(t.instance.resource_dir, "/tmp/fmu/resources");
    EXPECT_EQ(f.call("cset;i2=3;s4=793d"), "aset"); // k = 3, label = "y="
    EXPECT_EQ(t.k, 3);
    EXPECT_EQ(t.label, "y=");
    EXPECT_EQ(f.call("csetup1,1e-06,0.1,1,10"), "asetup");
    EXPECT_EQ(t.start_time, adas::at_seconds(0.1));
    EXPECT_EQ(t.stop_time, adas::at_seconds(10));
    EXPECT_EQ(t.tolerance(), 1e-6);
    EXPECT_EQ(f.call("center"), "aenter");
    EXPECT_EQ(f.call("cset;r0=1,1=2"), "aset");
    EXPECT_EQ(t.alias_writes, 1) << "b and b_alias share vr 1: both are written";
    EXPECT_EQ(f.call("cexit"), "aexit;r5=9;i6=0;b7=0;s8=");
    EXPECT_EQ(f.call("cstep0.002;r0=1.5"), "astep;r5=10.5;i6=1;b7=1;s8=793d31");
    EXPECT_EQ(t.last_t, adas::at_seconds(0.1));
    EXPECT_EQ(t.last_h, std::chrono::milliseconds(2));
    EXPECT_EQ(f.call("cget;r9,0;i10"), "aget;r9=21,0=1.5;i10=0");
    EXPECT_EQ(f.call("cset;i10=100"), "aset");
    EXPECT_EQ(f.call("cstep0.002@0.5;r1=0"), "astep;r5=104.5;i6=2;b7=1;s8=793d32");
    EXPECT_EQ(t.last_t, adas::at_seconds(0.5));
    EXPECT_EQ(t.time(), adas::at_seconds(0.502));
    EXPECT_EQ(f.call("ccancel"), "acancel");
    EXPECT_EQ(f.call("cterm"), "aterm");
    EXPECT_TRUE(t.terminated);
    EXPECT_EQ(f.call("cget;i6"), "aget;i6=2") << "values stay readable after terminate";
    EXPECT_EQ(f.call("cfree"), "afree");
    EXPECT_EQ(f.finish(), "returned");
}

TEST(FipTool, StepsNeverDrift)
{
    adder_tool t;
    fake_adapter f(t);
    initialize(f);
    for (int i = 0; i < 1000; ++i) ASSERT_TRUE(f.call("cstep0.001").starts_with("astep;"));
    // 0.1 + 1000 × 0.001 in integer nanoseconds, exactly.
    EXPECT_EQ(t.time().time_since_epoch().count(), 1'100'000'000);
    EXPECT_EQ(t.last_t.time_since_epoch().count(), 1'099'000'000);
}

TEST(FipTool, CallbackExceptionsBecomeStatuses)
{
    adder_tool t;
    fake_adapter f(t);
    initialize(f);
    EXPECT_EQ(f.call("cstep0.002;r0=13"), "e3 tool 'adder' in step at t=0.1 s: unlucky input a = 13");
    EXPECT_EQ(f.call("cstep2;r0=1"), "e2 tool 'adder' in step at t=0.1 s: h too large");
    EXPECT_EQ(f.call("cstep99"), "e4 tool 'adder' in step at t=0.1 s: the world ended");
    EXPECT_EQ(f.call("cstep0.5"), "astep;r5=2;i6=1;b7=1;s8=6e3d31") << "the stub goes on after a failure";
    EXPECT_EQ(f.call("cfree"), "afree");
    EXPECT_EQ(f.finish(), "returned");
}

TEST(FipTool, VariableResolutionErrors)
{
    {
        adder_tool t;
        fake_adapter f(t);
        ASSERT_EQ(f.call("chello2"), "ahello2,adder");
        const std::string e = f.call("cinstx;g;u;0;r0i:a,r1o:foo");
        EXPECT_TRUE(e.starts_with("e3 tool 'adder': unknown variable 'foo' (the FMU's modelDescription.xml declares it,"
                                  " the tool does not; the tool declares: a b k enabled label y steps"))
            << e;
        // After a failed cinst a corrected one is accepted.
        EXPECT_EQ(f.call("cinstx;g;u;0;r0i:a"), "ainst");
    }
    {
        adder_tool t;
        fake_adapter f(t);
        ASSERT_EQ(f.call("chello2"), "ahello2,adder");
        const std::string e = f.call("cinstx;g;u;0;i0i:a,r5i:y");
        EXPECT_TRUE(contains(e, "variable 'a' is Integer in the FMU but Real in the tool")) << e;
        EXPECT_TRUE(contains(e, "variable 'y' is input in the FMU but declared output by the tool")) << e;
    }
}

TEST(FipTool, BadCommandsAreAnsweredNotFatal)
{
    adder_tool t;
    fake_adapter f(t);
    EXPECT_EQ(f.call("center"), "e3 tool 'adder': expected 'chello' before any other command");
    EXPECT_EQ(f.call("chello1"), "e4 tool 'adder': the adapter speaks FIP version 1, this tool version 2: build the FMU"
                                 " and the tool from the same release");
    instantiate(f);
    EXPECT_EQ(f.call("cstepx"), "e3 tool 'adder': bad FIP payload: expected a Real at byte 5 of \"cstepx\"");
    EXPECT_EQ(f.call("xyz"), "e3 tool 'adder': bad FIP payload: expected a command ('c' followed by a verb) at byte 0"
                             " of \"xyz\"");
    EXPECT_TRUE(f.call("cbogus").starts_with("e3 tool 'adder': bad FIP payload: expected a command verb"));
    EXPECT_EQ(f.call("cstep0.1"), "e3 tool 'adder': 'cstep' is not allowed when instantiated (it needs step mode (after"
                                  " 'cexit'))");
    EXPECT_EQ(f.call("cset;r9=1"), "e3 tool 'adder': variable 'twice_y' is read-only in the tool (bound with a getter but"
                                   " no setter)");
    EXPECT_EQ(f.call("cset;r0=5,77=1"), "e3 tool 'adder': no Real variable with value reference 77 (cinst did not list it)");
    EXPECT_EQ(t.a, 0) << "a bad list changes nothing";
    EXPECT_EQ(f.call("cget;b99"), "e3 tool 'adder': no Boolean variable with value reference 99 (cinst did not list it)");
    EXPECT_EQ(f.call("cinsty;g;u;0;"), "e3 tool 'adder': 'cinst' is not allowed when instantiated (it needs a fresh"
                                       " connection)");
    EXPECT_EQ(f.call("csetup0,0,5,1,1"), "e3 tool 'adder': stop time 1.000000 s is before start time 5.000000 s");
    EXPECT_EQ(f.call("center"), "aenter") << "the stub still works";
    EXPECT_EQ(f.call("cfree"), "afree");
    EXPECT_EQ(f.finish(), "returned");
}

TEST(FipTool, TimesOutOfRangeAreAnsweredNotFatal)
{
    adder_tool t;
    fake_adapter f(t);
    instantiate(f);
    EXPECT_EQ(f.call("csetup0,0,1e300,0,0"), "e3 tool 'adder': start time " + std::to_string(1e300) +
                                                " s is out of range (a finite number of seconds, at most 1e9 in magnitude)");
    EXPECT_TRUE(f.call("csetup0,0,0,1,1e10").starts_with("e3 tool 'adder': stop time 10000000000.000000 s is out of"));
    EXPECT_EQ(f.call("csetup0,0,0,1,10"), "asetup");
    EXPECT_EQ(f.call("center"), "aenter");
    EXPECT_EQ(f.call("cexit"), "aexit;r5=0;i6=0;b7=0;s8=");
    EXPECT_TRUE(f.call("cstep1e10").starts_with("e3 tool 'adder': communication step size 10000000000.000000 s is out"));
    EXPECT_TRUE(f.call("cstep0.1@-2e9").starts_with("e3 tool 'adder': step start time -2000000000.000000 s is out"));
    EXPECT_EQ(f.call("cstep-0.1"), "e3 tool 'adder': negative communication step size -0.100000 s");
    EXPECT_EQ(t.steps, 0) << "no bad step reached the tool";
    EXPECT_EQ(f.call("cstep0.1"), "astep;r5=0;i6=1;b7=0;s8=6e3d31") << "the first step counts 1";
    EXPECT_EQ(f.call("cfree"), "afree");
    EXPECT_EQ(f.finish(), "returned");
}

TEST(FipTool, FmuState)
{
    adder_tool t;
    fake_adapter f(t);
    initialize(f);
    EXPECT_EQ(f.call("cstep0.1;r0=1"), "astep;r5=2;i6=1;b7=1;s8=6e3d31");
    EXPECT_EQ(f.call("csget"), "asget1");
    EXPECT_EQ(f.call("cstep0.1;r0=5"), "astep;r5=10;i6=2;b7=1;s8=6e3d32");
    EXPECT_EQ(f.call("csset1"), "asset");
    EXPECT_EQ(t.time(), adas::at_seconds(0.2)) << "the stub restores its time too";
    EXPECT_EQ(f.call("cget;r0,5;i6"), "aget;r0=1,5=2;i6=1");
    EXPECT_EQ(f.call("csfree1"), "asfree");
    EXPECT_EQ(f.call("csset1"), "e3 tool 'adder': unknown FMU state id 1 (never saved, or already freed)");
    EXPECT_EQ(f.call("creset"), "areset");
    EXPECT_EQ(t.steps, 0);
    EXPECT_EQ(f.call("cexit"), "e3 tool 'adder': 'cexit' is not allowed when instantiated (it needs initialization mode)");

    minimal_tool m;
    fake_adapter g(m);
    ASSERT_EQ(g.call("chello2"), "ahello2,minimal");
    ASSERT_EQ(g.call("cinstm;g;u;0;r0o:x"), "ainst");
    const std::string e = g.call("csget");
    EXPECT_EQ(e, "e3 tool 'minimal': does not support FMU state (fmi2GetFMUstate/SetFMUstate): the tool does not"
                 " override save_state()");
    EXPECT_TRUE(g.call("csset1").starts_with("e3 tool 'minimal': does not support FMU state"));
    EXPECT_EQ(g.call("creset"), "e3 tool 'minimal' in reset: fmi2Reset is not supported by this tool (it does not"
                                " override fip::tool::reset())");
}

TEST(FipTool, LogFramesComeBeforeTheAnswer)
{
    adder_tool t;
    fake_adapter f(t);
    ASSERT_EQ(f.call("chello2"), "ahello2,adder");
    ASSERT_EQ(f.call("cinstx;g;u;0;" + adder_variables), "ainst");
    ASSERT_EQ(f.call("csetup0,0,0,0,0"), "asetup");
    ASSERT_EQ(f.call("center"), "aenter");
    EXPECT_TRUE(f.logs.empty()) << "status OK messages need loggingOn";
    ASSERT_EQ(f.call("cexit"), "aexit;r5=0;i6=0;b7=0;s8=");
    ASSERT_TRUE(f.call("cstep0.1;r0=-1").starts_with("astep"));
    ASSERT_EQ(f.logs.size(), 1u);
    EXPECT_EQ(f.logs[0], "l1 warning: a is negative") << "warnings always pass";

    ASSERT_EQ(f.call("cdebug1;info"), "adebug");
    t.log_info("from another thread, while idle"); // delivered with the next answer
    std::thread([&] { t.log(status::ok, "other", "filtered out by category"); }).join();
    ASSERT_TRUE(f.call("cstep0.1;r0=1").starts_with("astep"));
    ASSERT_EQ(f.logs.size(), 2u);
    EXPECT_EQ(f.logs[1], "l0 info: from another thread, while idle");
    EXPECT_EQ(f.call("cfree"), "afree");
}

TEST(FipTool, EofEndsTheLoopWithAnError)
{
    adder_tool t;
    auto f = std::make_unique<fake_adapter>(t);
    ASSERT_EQ(f->call("chello2"), "ahello2,adder");
    f->conn().close();
    const std::string how = f->finish();
    EXPECT_TRUE(how.starts_with("threw: in-process peer closed the FIP connection")) << how;
}

TEST(FipServe, ExitStatusOfATool)
{
    // cfree → 0, the adapter's EOF → 1.
    for (const bool clean : {true, false}) {
        const std::string path = "/tmp/fip-serve-" + std::to_string(::getpid()) + (clean ? "-a" : "-b") + ".sock";
        listener l(endpoint::unix_socket(path));
        adder_tool t;
        std::string arg0 = "adder", arg1 = "--fip", arg2 = "unix:" + path;
        char* argv[] = {arg0.data(), arg1.data(), arg2.data(), nullptr};
        std::atomic<int> status{-1};
        testing::internal::CaptureStderr();
        std::thread tool_thread([&] { status = serve(t, 3, argv); });
        connection c = l.accept(2000ms);
        c.send_frame("chello2");
        EXPECT_EQ(c.receive_frame(2000ms), "ahello2,adder");
        if (clean) {
            c.send_frame("cfree");
            EXPECT_EQ(c.receive_frame(2000ms), "afree");
        }
        c.close();
        tool_thread.join();
        const std::string err = testing::internal::GetCapturedStderr();
        if (clean) {
            EXPECT_EQ(status, 0);
        } else {
            EXPECT_EQ(status, 1);
            EXPECT_TRUE(contains(err, "tool 'adder': unix:" + path + " closed the FIP connection: the master has gone"
                                      " away (exited or crashed); stopping"))
                << err;
        }
    }
}

TEST(FipServe, ListenMode)
{
    const std::string path = "/tmp/fip-serve-" + std::to_string(::getpid()) + "-listen.sock";
    minimal_tool t;
    serve_options o;
    o.listen_on = endpoint::unix_socket(path);
    std::atomic<int> status{-1};
    testing::internal::CaptureStdout();
    std::thread tool_thread([&] { status = serve(t, o); });
    connection c = connect(endpoint::unix_socket(path), 2000ms);
    c.send_frame("chello2");
    EXPECT_EQ(c.receive_frame(2000ms), "ahello2,minimal");
    c.send_frame("cfree");
    EXPECT_EQ(c.receive_frame(2000ms), "afree");
    tool_thread.join();
    EXPECT_EQ(status, 0);
    EXPECT_TRUE(contains(testing::internal::GetCapturedStdout(), "listening on unix:" + path));
}

TEST(FipServe, Options)
{
    std::vector<std::string> args{"tool", "--net", "x.net", "--fip", "tcp:5000", "--fip-spin=50", "--fip-timeout",
                                  "250", "-v"};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    int argc = static_cast<int>(args.size());
    const serve_options o = extract_serve_options(argc, argv.data());
    ASSERT_EQ(argc, 4);
    EXPECT_STREQ(argv[1], "--net");
    EXPECT_STREQ(argv[2], "x.net");
    EXPECT_STREQ(argv[3], "-v");
    EXPECT_EQ(argv[4], nullptr);
    ASSERT_TRUE(o.connect_to);
    EXPECT_EQ(o.connect_to->to_string(), "tcp:127.0.0.1:5000");
    EXPECT_EQ(o.spin, 50us);
    EXPECT_EQ(o.connect_timeout, 250ms);
    EXPECT_EQ(o.program, "tool");

    const auto parse = [](std::vector<std::string> a) {
        std::vector<char*> v;
        for (auto& s : a) v.push_back(s.data());
        v.push_back(nullptr);
        int n = static_cast<int>(a.size());
        return extract_serve_options(n, v.data());
    };
    EXPECT_THROW(parse({"t", "--fip-spin", "x"}), adas::error);
    EXPECT_THROW(parse({"t", "--fip"}), adas::error);
    EXPECT_THROW(parse({"t", "--fip-bogus"}), adas::error);
    EXPECT_THROW(parse({"t", "--fip", "tcp:1", "--fip-listen", "tcp:2"}), adas::error);
    ::setenv("FIP_ENDPOINT", "unix:/tmp/from-env.sock", 1);
    EXPECT_EQ(parse({"t"}).connect_to->path, "/tmp/from-env.sock");
    EXPECT_EQ(parse({"t", "--fip", "unix:/tmp/arg.sock"}).connect_to->path, "/tmp/arg.sock") << "the option wins";
    ::unsetenv("FIP_ENDPOINT");
    EXPECT_FALSE(parse({"t"}).connect_to);

    minimal_tool t;
    std::string a0 = "minimal", a1 = "--help", a2 = "--bogus";
    {
        char* argv2[] = {a0.data(), a1.data(), nullptr};
        testing::internal::CaptureStdout();
        EXPECT_EQ(serve(t, 2, argv2), 0);
        const std::string out = testing::internal::GetCapturedStdout();
        EXPECT_TRUE(contains(out, "Usage: minimal [--fip ENDPOINT | --fip-listen ENDPOINT]")) << out;
        EXPECT_TRUE(contains(out, "x\tReal\toutput\t0")) << out;
    }
    {
        char* argv3[] = {a0.data(), a2.data(), nullptr};
        testing::internal::CaptureStderr();
        EXPECT_EQ(serve(t, 2, argv3), 2);
        EXPECT_TRUE(contains(testing::internal::GetCapturedStderr(), "unknown argument '--bogus'"));
    }
    {
        char* argv4[] = {a0.data(), nullptr};
        testing::internal::CaptureStderr();
        EXPECT_EQ(serve(t, 1, argv4), 2);
        EXPECT_TRUE(contains(testing::internal::GetCapturedStderr(), "no FIP endpoint"));
    }
    {
        serve_options o2;
        o2.connect_to = endpoint::unix_socket("/tmp/fip-nobody-" + std::to_string(::getpid()) + ".sock");
        o2.connect_timeout = 50ms;
        testing::internal::CaptureStderr();
        EXPECT_EQ(serve(t, o2), 1);
        EXPECT_TRUE(contains(testing::internal::GetCapturedStderr(), "cannot connect to unix:/tmp/fip-nobody-"));
    }
}

TEST(FipServe, DescribeVariables)
{
    adder_tool t;
    std::ostringstream out;
    describe_variables(t, out);
    const std::string s = out.str();
    EXPECT_TRUE(s.starts_with("name\ttype\tcausality\tstart\tunit\tdescription\n")) << s;
    EXPECT_TRUE(contains(s, "a\tReal\tinput\t0\tm\t\n")) << s;
    EXPECT_TRUE(contains(s, "k\tInteger\tparameter\t2\t\tgain\n")) << s;
    EXPECT_TRUE(contains(s, "enabled\tBoolean\tparameter\ttrue\t\t\n")) << s;
    EXPECT_TRUE(contains(s, "label\tString\tparameter\tn=\t\t\n")) << s;
    EXPECT_TRUE(contains(s, "twice_y\tReal\t\t0\t\t\n")) << s;
}

TEST(FipServe, DeclaringANameTwiceIsAnError)
{
    struct twice : tool {
        twice() : tool("twice") {}
        void declare(variables& v) override
        {
            v.bind("x", x);
            v.bind("x", x);
        }
        void step(adas::sim_time, adas::sim_duration) override {}
        double x = 0;
    } t;
    EXPECT_THROW(t.declared_variables(), adas::error);
}

TEST(FipServe, FileUris)
{
    EXPECT_EQ(path_from_file_uri("file:///tmp/a%20b/resources"), "/tmp/a b/resources");
    EXPECT_EQ(path_from_file_uri("file:/tmp/x"), "/tmp/x");
    EXPECT_EQ(path_from_file_uri("file://localhost/tmp/x"), "/tmp/x");
    EXPECT_EQ(path_from_file_uri("file://otherhost/tmp/x"), "");
    EXPECT_EQ(path_from_file_uri("http://x/y"), "");
}

// --- Start-up authentication (PROTOCOL.md, "Authentication") -------------------------------------------------------

namespace {

const std::string test_secret = "0123456789abcdef0123456789abcdef";

/// Sends `cauth` with a fresh nonce; checks the tool's answer and returns (adapter nonce, tool nonce).
std::pair<nonce, nonce> challenge_tool(fake_adapter& f, const std::string& secret)
{
    const nonce mine = random_nonce();
    std::string cmd;
    append_auth(cmd, mine);
    const std::string answer = f.call(cmd);
    const auth_ack a = read_auth_ack(answer);
    EXPECT_TRUE(same_proof(a.tool_proof, tool_proof(secret, mine, a.tool_nonce))) << answer;
    return {mine, a.tool_nonce};
}

std::string prove(const proof& p)
{
    std::string cmd;
    append_prove(cmd, p);
    return cmd;
}

} // namespace

TEST(FipToolAuth, ProvesItKnowsTheSecretAndAcceptsTheAdaptersProof)
{
    adder_tool t;
    fake_adapter f(t, test_secret);
    ASSERT_EQ(f.call("chello2"), "ahello2,adder");
    const auto [mine, theirs] = challenge_tool(f, test_secret);
    EXPECT_EQ(f.call(prove(adapter_proof(test_secret, mine, theirs))), "aprove");
    EXPECT_EQ(f.call("cinstadder1;{guid};file%3A///tmp/fmu/resources;0;" + adder_variables), "ainst");
    EXPECT_EQ(f.call("cfree"), "afree");
    EXPECT_EQ(f.finish(), "returned");
}

TEST(FipToolAuth, EachChallengeGetsAFreshNonceAndAnswer)
{
    adder_tool t1, t2;
    fake_adapter f1(t1, test_secret), f2(t2, test_secret);
    ASSERT_EQ(f1.call("chello2"), "ahello2,adder");
    ASSERT_EQ(f2.call("chello2"), "ahello2,adder");
    const nonce same = random_nonce();
    std::string cmd;
    append_auth(cmd, same);
    const auth_ack a1 = read_auth_ack(f1.call(cmd)), a2 = read_auth_ack(f2.call(cmd));
    // The tool's own nonce makes its proof differ even for a replayed challenge: a recorded answer is worth nothing.
    EXPECT_NE(a1.tool_nonce, a2.tool_nonce);
    EXPECT_FALSE(same_proof(a1.tool_proof, a2.tool_proof));
}

TEST(FipToolAuth, RefusesAWrongProofAndEndsTheConnection)
{
    adder_tool t;
    fake_adapter f(t, test_secret);
    ASSERT_EQ(f.call("chello2"), "ahello2,adder");
    const auto [mine, theirs] = challenge_tool(f, test_secret);
    const std::string e = f.call(prove(adapter_proof("another secret, 32 bytes long...", mine, theirs)));
    EXPECT_TRUE(e.starts_with("e4 tool 'adder': the adapter's proof does not match")) << e;
    EXPECT_TRUE(f.finish().starts_with("threw: the adapter's proof does not match"));
    EXPECT_FALSE(t.terminated);
}

TEST(FipToolAuth, RefusesItsOwnProofReflectedBack)
{
    adder_tool t;
    fake_adapter f(t, test_secret);
    ASSERT_EQ(f.call("chello2"), "ahello2,adder");
    const nonce mine = random_nonce();
    std::string cmd;
    append_auth(cmd, mine);
    const auth_ack a = read_auth_ack(f.call(cmd));
    EXPECT_TRUE(f.call(prove(a.tool_proof)).starts_with("e4 tool 'adder': the adapter's proof does not match"));
}

TEST(FipToolAuth, RefusesAnAdapterThatDoesNotAuthenticate)
{
    adder_tool t;
    fake_adapter f(t, test_secret);
    ASSERT_EQ(f.call("chello2"), "ahello2,adder");
    const std::string e = f.call("cinstadder1;{guid};file%3A///tmp/fmu/resources;0;" + adder_variables);
    EXPECT_TRUE(e.starts_with("e4 tool 'adder': this tool has a FIP secret and serves only an adapter that proves it "
                              "knows it, but the adapter sent 'cinst' without authenticating"))
        << e;
    EXPECT_TRUE(f.finish().starts_with("threw: this tool has a FIP secret"));
    EXPECT_EQ(t.instance.instance_name, "") << "nothing reached the tool";
}

TEST(FipToolAuth, RefusesAProofBeforeTheChallenge)
{
    adder_tool t;
    fake_adapter f(t, test_secret);
    ASSERT_EQ(f.call("chello2"), "ahello2,adder");
    EXPECT_EQ(f.call(prove(proof{})), "e4 tool 'adder': 'cprove' without 'cauth' before it");
    EXPECT_TRUE(f.finish().starts_with("threw:"));
}

TEST(FipToolAuth, AToolWithoutASecretSaysSoWhenChallenged)
{
    adder_tool t;
    fake_adapter f(t);
    ASSERT_EQ(f.call("chello2"), "ahello2,adder");
    std::string cmd;
    append_auth(cmd, random_nonce());
    EXPECT_TRUE(f.call(cmd).starts_with("e4 tool 'adder': the adapter asks this tool to authenticate, but the tool has "
                                        "no FIP secret"));
}

TEST(FipToolAuth, ThePerLaunchSecretIsTakenOutOfTheEnvironment)
{
    ::setenv("FIP_SECRET", test_secret.c_str(), 1);
    char prog[] = "tool";
    char* argv[] = {prog, nullptr};
    int argc = 1;
    const serve_options o = extract_serve_options(argc, argv);
    EXPECT_EQ(o.secret, test_secret);
    EXPECT_EQ(std::getenv("FIP_SECRET"), nullptr) << "the tool's own children must not inherit it";
}
