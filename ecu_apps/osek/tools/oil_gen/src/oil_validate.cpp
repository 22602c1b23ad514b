// From the OIL syntax tree to a checked configuration: attribute names and values, references, limits.
#include <algorithm>
#include <map>
#include <set>

#include "adas/core/error.h"
#include "adas/osek/oil.h"

namespace adas::osek {
namespace {

class checker {
public:
    explicit checker(const oil_file& f) : f_(f) {}

    [[noreturn]] void fail(oil_location at, const std::string& msg) const
    {
        throw adas::error(f_.path + ":" + std::to_string(at.line) + ":" + std::to_string(at.column) + ": error: " + msg);
    }

    std::uint32_t number(const oil_attribute& a, std::uint64_t lo, std::uint64_t hi) const
    {
        if (!a.is_number) fail(a.at, a.name + " wants a number, not '" + a.value + "'");
        std::uint64_t v = 0;
        try {
            std::size_t used = 0;
            v = std::stoull(a.value, &used, 0);
            if (used != a.value.size()) throw std::invalid_argument("trailing");
        } catch (const std::exception&) {
            fail(a.at, a.name + ": '" + a.value + "' is not a number (decimal or 0x hex)");
        }
        if (v < lo || v > hi)
            fail(a.at, a.name + " = " + a.value + " is out of range (" + std::to_string(lo) + " … " + std::to_string(hi) + ")");
        return static_cast<std::uint32_t>(v);
    }

    bool boolean(const oil_attribute& a) const
    {
        if (a.value == "TRUE") return true;
        if (a.value == "FALSE") return false;
        fail(a.at, a.name + " wants TRUE or FALSE, not '" + a.value + "'");
    }

    const std::string& one_of(const oil_attribute& a, std::initializer_list<const char*> allowed) const
    {
        std::string list;
        for (const char* s : allowed) {
            if (a.value == s) return a.value;
            list += (list.empty() ? "" : ", ") + std::string(s);
        }
        fail(a.at, a.name + " = " + a.value + " is not supported (allowed: " + list + ")");
    }

    [[noreturn]] void unknown(const oil_attribute& a, const std::string& where, const char* allowed) const
    {
        fail(a.at, "unknown attribute " + a.name + " in " + where + " (allowed here: " + allowed + ")");
    }

    // Attributes that may appear once.
    void once(const oil_object& o)
    {
        std::set<std::string> seen;
        for (const auto& a : o.attributes) {
            if (a.name == "RESOURCE" || a.name == "EVENT") continue;
            if (!seen.insert(a.name).second) fail(a.at, a.name + " given twice in " + o.type + " " + o.name);
        }
    }

    const oil_file& f_;
};

std::vector<std::string> appmodes_of(const checker& ck, const oil_attribute& autostart)
{
    std::vector<std::string> out;
    for (const auto& c : autostart.children)
        if (c.name == "APPMODE") out.push_back(c.value);
    (void)ck;
    return out;
}

} // namespace

oil_config validate(const oil_file& file)
{
    checker ck(file);
    oil_config cfg;
    cfg.path = file.path;
    cfg.appmodes.push_back("OSDEFAULTAPPMODE");
    cfg.resources.push_back({"RES_SCHEDULER"});

    std::map<std::string, const oil_object*> names;
    bool have_os = false;
    struct pending_ref {
        std::string kind, name;
        oil_location at;
    };
    std::vector<pending_ref> refs;

    for (const auto& o : file.objects) {
        if (o.type != "OS" && o.type != "APPMODE") {
            if (o.name == "RES_SCHEDULER" && o.type == "RESOURCE") continue; // declared implicitly
            auto [it, fresh] = names.emplace(o.name, &o);
            if (!fresh)
                ck.fail(o.at, o.type + " " + o.name + ": the name is already used by the " + it->second->type + " at line " +
                                  std::to_string(it->second->at.line));
        }
        ck.once(o);
        if (o.type == "OS") {
            if (have_os) ck.fail(o.at, "a second OS object");
            have_os = true;
            cfg.os.name = o.name;
            for (const auto& a : o.attributes) {
                if (a.name == "STATUS") cfg.os.extended = ck.one_of(a, {"STANDARD", "EXTENDED"}) == "EXTENDED";
                else if (a.name == "STARTUPHOOK") cfg.os.startup_hook = ck.boolean(a);
                else if (a.name == "SHUTDOWNHOOK") cfg.os.shutdown_hook = ck.boolean(a);
                else if (a.name == "ERRORHOOK") cfg.os.error_hook = ck.boolean(a);
                else if (a.name == "PRETASKHOOK") cfg.os.pretask_hook = ck.boolean(a);
                else if (a.name == "POSTTASKHOOK") cfg.os.posttask_hook = ck.boolean(a);
                else if (a.name == "TRACE") cfg.os.trace = ck.boolean(a);
                else if (a.name == "USEGETSERVICEID" || a.name == "USEPARAMETERACCESS" || a.name == "USERESSCHEDULER") ck.boolean(a);
                else
                    ck.unknown(a, "OS", "STATUS, STARTUPHOOK, SHUTDOWNHOOK, ERRORHOOK, PRETASKHOOK, POSTTASKHOOK, TRACE, "
                                        "USEGETSERVICEID, USEPARAMETERACCESS, USERESSCHEDULER");
            }
        } else if (o.type == "APPMODE") {
            for (const auto& a : o.attributes)
                if (a.name != "DEFAULT") ck.unknown(a, "APPMODE", "DEFAULT");
            if (o.name != "OSDEFAULTAPPMODE") {
                if (std::find(cfg.appmodes.begin(), cfg.appmodes.end(), o.name) != cfg.appmodes.end())
                    ck.fail(o.at, "APPMODE " + o.name + " declared twice");
                cfg.appmodes.push_back(o.name);
            }
        } else if (o.type == "TASK") {
            task_config t;
            t.name = o.name;
            bool prio = false;
            for (const auto& a : o.attributes) {
                if (a.name == "PRIORITY") {
                    t.priority = ck.number(a, 0, 0xFFFFFFFFu);
                    prio = true;
                } else if (a.name == "SCHEDULE") {
                    t.preemptive = ck.one_of(a, {"FULL", "NON"}) == "FULL";
                } else if (a.name == "ACTIVATION") {
                    t.activation = ck.number(a, 1, 255);
                } else if (a.name == "AUTOSTART") {
                    if (ck.boolean(a)) {
                        for (const auto& c : a.children)
                            if (c.name != "APPMODE") ck.unknown(c, "TASK AUTOSTART", "APPMODE");
                        t.autostart_modes = appmodes_of(ck, a);
                        if (t.autostart_modes.empty()) t.autostart_modes.push_back("OSDEFAULTAPPMODE");
                        for (const auto& c : a.children) refs.push_back({"APPMODE", c.value, c.at});
                    }
                } else if (a.name == "RESOURCE") {
                    t.resources.push_back(a.value);
                    refs.push_back({"RESOURCE", a.value, a.at});
                } else if (a.name == "EVENT") {
                    t.events.push_back(a.value);
                    refs.push_back({"EVENT", a.value, a.at});
                } else if (a.name == "STACKSIZE") {
                    t.stack_size = (ck.number(a, 512, 1u << 24) + 7u) & ~7u;
                } else {
                    ck.unknown(a, "TASK", "PRIORITY, SCHEDULE, ACTIVATION, AUTOSTART, RESOURCE, EVENT, STACKSIZE");
                }
            }
            if (!prio) ck.fail(o.at, "TASK " + o.name + " has no PRIORITY");
            cfg.tasks.push_back(std::move(t));
        } else if (o.type == "COUNTER") {
            counter_config c;
            c.name = o.name;
            for (const auto& a : o.attributes) {
                if (a.name == "MAXALLOWEDVALUE") c.maxallowedvalue = ck.number(a, 1, 0xFFFFFFFFu);
                else if (a.name == "TICKSPERBASE") c.ticksperbase = ck.number(a, 1, 0xFFFFFFFFu);
                else if (a.name == "MINCYCLE") c.mincycle = ck.number(a, 1, 0xFFFFFFFFu);
                else if (a.name == "TIMER") c.timer = ck.number(a, 0, 3);
                else if (a.name == "TICKTIME_US") c.tick_us = ck.number(a, 1, 0xFFFFFFFFu);
                else if (a.name == "ISRPRIORITY") c.isr_priority = ck.number(a, 0, 0xFFFFFFFFu);
                else ck.unknown(a, "COUNTER", "MAXALLOWEDVALUE, TICKSPERBASE, MINCYCLE, TIMER, TICKTIME_US, ISRPRIORITY");
            }
            if (c.mincycle > c.maxallowedvalue) ck.fail(o.at, "COUNTER " + o.name + ": MINCYCLE exceeds MAXALLOWEDVALUE");
            cfg.counters.push_back(c);
        } else if (o.type == "ALARM") {
            alarm_config al;
            al.name = o.name;
            for (const auto& a : o.attributes) {
                if (a.name == "COUNTER") {
                    al.counter = a.value;
                    refs.push_back({"COUNTER", a.value, a.at});
                } else if (a.name == "ACTION") {
                    al.action = ck.one_of(a, {"ACTIVATETASK", "SETEVENT", "ALARMCALLBACK"});
                    for (const auto& c : a.children) {
                        if (c.name == "TASK" && al.action != "ALARMCALLBACK") {
                            al.task = c.value;
                            refs.push_back({"TASK", c.value, c.at});
                        } else if (c.name == "EVENT" && al.action == "SETEVENT") {
                            al.event = c.value;
                            refs.push_back({"EVENT", c.value, c.at});
                        } else if (c.name == "ALARMCALLBACKNAME" && al.action == "ALARMCALLBACK") {
                            al.callback = c.value;
                        } else {
                            ck.unknown(c, "ACTION = " + al.action,
                                       al.action == "ACTIVATETASK" ? "TASK" : al.action == "SETEVENT" ? "TASK, EVENT" : "ALARMCALLBACKNAME");
                        }
                    }
                    if (al.action != "ALARMCALLBACK" && al.task.empty()) ck.fail(a.at, "ACTION = " + al.action + " needs { TASK = …; }");
                    if (al.action == "SETEVENT" && al.event.empty()) ck.fail(a.at, "ACTION = SETEVENT needs { EVENT = …; }");
                    if (al.action == "ALARMCALLBACK" && al.callback.empty())
                        ck.fail(a.at, "ACTION = ALARMCALLBACK needs { ALARMCALLBACKNAME = \"name\"; }");
                } else if (a.name == "AUTOSTART") {
                    if (ck.boolean(a)) {
                        bool time = false;
                        for (const auto& c : a.children) {
                            if (c.name == "ALARMTIME") {
                                al.alarmtime = ck.number(c, 0, 0xFFFFFFFFu);
                                time = true;
                            } else if (c.name == "CYCLETIME") {
                                al.cycletime = ck.number(c, 0, 0xFFFFFFFFu);
                            } else if (c.name == "APPMODE") {
                                al.autostart_modes.push_back(c.value);
                                refs.push_back({"APPMODE", c.value, c.at});
                            } else if (c.name == "TYPE") {
                                al.absolute = ck.one_of(c, {"RELATIVE", "ABSOLUTE"}) == "ABSOLUTE";
                            } else {
                                ck.unknown(c, "ALARM AUTOSTART", "ALARMTIME, CYCLETIME, APPMODE, TYPE");
                            }
                        }
                        if (!time) ck.fail(a.at, "ALARM " + o.name + ": AUTOSTART = TRUE needs ALARMTIME");
                        if (al.autostart_modes.empty()) al.autostart_modes.push_back("OSDEFAULTAPPMODE");
                    }
                } else {
                    ck.unknown(a, "ALARM", "COUNTER, ACTION, AUTOSTART");
                }
            }
            if (al.counter.empty()) ck.fail(o.at, "ALARM " + o.name + " has no COUNTER");
            if (al.action.empty()) ck.fail(o.at, "ALARM " + o.name + " has no ACTION");
            cfg.alarms.push_back(al);
        } else if (o.type == "RESOURCE") {
            resource_config r{o.name, false};
            for (const auto& a : o.attributes) {
                if (a.name == "RESOURCEPROPERTY") r.internal = ck.one_of(a, {"STANDARD", "INTERNAL"}) == "INTERNAL";
                else ck.unknown(a, "RESOURCE", "RESOURCEPROPERTY");
            }
            cfg.resources.push_back(r);
        } else if (o.type == "EVENT") {
            event_config e;
            e.name = o.name;
            for (const auto& a : o.attributes) {
                if (a.name == "MASK") {
                    if (!(a.value == "AUTO" && !a.is_number)) e.mask = ck.number(a, 1, 0xFFFFFFFFu);
                } else {
                    ck.unknown(a, "EVENT", "MASK");
                }
            }
            cfg.events.push_back(e);
        } else if (o.type == "ISR") {
            isr_config i;
            i.name = o.name;
            bool src = false;
            for (const auto& a : o.attributes) {
                if (a.name == "CATEGORY") i.category = ck.number(a, 1, 2);
                else if (a.name == "PRIORITY") i.priority = ck.number(a, 0, 0xFFFFFFFFu);
                else if (a.name == "SOURCE") {
                    i.source = ck.number(a, 0, 31);
                    src = true;
                } else if (a.name == "RESOURCE") {
                    if (a.value == "RES_SCHEDULER") ck.fail(a.at, "ISR " + o.name + ": RES_SCHEDULER is for tasks only");
                    i.resources.push_back(a.value);
                    refs.push_back({"RESOURCE", a.value, a.at});
                } else {
                    ck.unknown(a, "ISR", "CATEGORY, PRIORITY, SOURCE, RESOURCE");
                }
            }
            if (!src) ck.fail(o.at, "ISR " + o.name + " has no SOURCE (its VIC interrupt source 0…31)");
            if (i.category == 1 && !i.resources.empty())
                ck.fail(o.at, "ISR " + o.name + ": a category-1 ISR calls no OS services, so it cannot use RESOURCE " + i.resources[0] +
                                  " (make it CATEGORY = 2)");
            cfg.isrs.push_back(i);
        } else {
            ck.fail(o.at, "unknown object type " + o.type + " (supported: OS, TASK, ALARM, COUNTER, RESOURCE, EVENT, ISR, APPMODE)");
        }
    }
    if (!have_os) ck.fail({1, 1}, "no OS object in the CPU block");

    // References.
    auto find_type = [&](const std::string& n) -> std::string {
        auto it = names.find(n);
        return it == names.end() ? "" : it->second->type;
    };
    for (const auto& r : refs) {
        if (r.kind == "APPMODE") {
            if (std::find(cfg.appmodes.begin(), cfg.appmodes.end(), r.name) == cfg.appmodes.end())
                ck.fail(r.at, "APPMODE " + r.name + " is not declared (add APPMODE " + r.name + " {};)");
        } else if (r.kind == "RESOURCE" && r.name == "RES_SCHEDULER") {
        } else if (find_type(r.name) != r.kind) {
            ck.fail(r.at, r.kind + " " + r.name + " is not declared" +
                              (find_type(r.name).empty() ? "" : " (" + r.name + " is a " + find_type(r.name) + ")"));
        }
    }
    // Internal resources: at most one per task, not for NON tasks (theirs is the top level's), not in ISRs.
    auto is_internal = [&](const std::string& n) {
        return std::any_of(cfg.resources.begin(), cfg.resources.end(), [&](auto& r) { return r.name == n && r.internal; });
    };
    for (const auto& o : file.objects) {
        if (o.type != "TASK" && o.type != "ISR") continue;
        std::string internal;
        for (const auto& a : o.attributes) {
            if (a.name != "RESOURCE" || !is_internal(a.value)) continue;
            if (o.type == "ISR")
                ck.fail(a.at, "ISR " + o.name + ": RESOURCE " + a.value + " is INTERNAL (internal resources belong to tasks; use a STANDARD one)");
            if (!internal.empty())
                ck.fail(a.at, "TASK " + o.name + " lists a second INTERNAL resource " + a.value + " (it has " + internal + "; a task has at most one)");
            internal = a.value;
            for (const auto& b : o.attributes)
                if (b.name == "SCHEDULE" && b.value == "NON")
                    ck.fail(a.at, "TASK " + o.name + " is SCHEDULE = NON, which is already an internal resource (the top task level); "
                                                     "it cannot also have INTERNAL " + a.value);
        }
    }
    for (const auto& al : cfg.alarms) {
        const oil_object* o = names.at(al.name);
        const auto& counter = *std::find_if(cfg.counters.begin(), cfg.counters.end(), [&](auto& c) { return c.name == al.counter; });
        if (al.action == "SETEVENT") {
            const auto& t = *std::find_if(cfg.tasks.begin(), cfg.tasks.end(), [&](auto& x) { return x.name == al.task; });
            if (std::find(t.events.begin(), t.events.end(), al.event) == t.events.end())
                ck.fail(o->at, "ALARM " + al.name + " sets EVENT " + al.event + " of TASK " + al.task + ", which does not list it");
        }
        if (al.cycletime && (al.cycletime < counter.mincycle || al.cycletime > counter.maxallowedvalue))
            ck.fail(o->at, "ALARM " + al.name + ": CYCLETIME " + std::to_string(al.cycletime) + " is outside MINCYCLE … MAXALLOWEDVALUE of COUNTER " +
                               counter.name);
        if (al.alarmtime > counter.maxallowedvalue || (!al.absolute && !al.autostart_modes.empty() && al.alarmtime == 0))
            ck.fail(o->at, "ALARM " + al.name + ": ALARMTIME must be 1 … MAXALLOWEDVALUE (relative) of COUNTER " + counter.name);
    }

    // Event masks: explicit ones first, AUTO gets the lowest free bit.
    std::uint32_t used = 0;
    for (const auto& e : cfg.events) used |= e.mask.value_or(0);
    for (auto& e : cfg.events)
        if (!e.mask) {
            if (used == 0xFFFFFFFFu) ck.fail(names.at(e.name)->at, "more than 32 event bits");
            const std::uint32_t bit = ~used & (used + 1u);
            e.mask = bit;
            used |= bit;
        }

    // Limits and interrupt sources.
    if (cfg.tasks.size() > 255) ck.fail(names.at(cfg.tasks[255].name)->at, "more than 255 tasks");
    std::size_t standard = 0;
    for (const auto& r : cfg.resources)
        if (!r.internal && ++standard > 32) ck.fail(names.at(r.name)->at, "more than 31 standard resources (plus RES_SCHEDULER)");
    if (cfg.appmodes.size() > 32) ck.fail({1, 1}, "more than 32 application modes");
    std::set<std::uint32_t> prios;
    for (const auto& t : cfg.tasks) prios.insert(t.priority);
    if (prios.size() > 32) ck.fail(names.at(cfg.tasks.back().name)->at, "more than 32 different task priorities");
    std::map<std::uint32_t, std::string> sources;
    for (const auto& c : cfg.counters) {
        if (!c.timer) continue;
        const std::uint32_t src = *c.timer < 2 ? 4u : 5u;
        if (!sources.emplace(src, c.name).second)
            ck.fail(names.at(c.name)->at, "COUNTER " + c.name + ": TIMER " + std::to_string(*c.timer) + " shares VIC source " +
                                              std::to_string(src) + " with COUNTER " + sources[src] + " (timers 0/1 and 2/3 share one; use the other pair)");
    }
    for (const auto& i : cfg.isrs)
        if (!sources.emplace(i.source, i.name).second)
            ck.fail(names.at(i.name)->at, "ISR " + i.name + ": VIC source " + std::to_string(i.source) + " is already taken by " + sources[i.source]);
    if (sources.size() > 16) ck.fail({1, 1}, "more than 16 interrupt sources (the VIC has 16 vectored slots)");
    return cfg;
}

} // namespace adas::osek
