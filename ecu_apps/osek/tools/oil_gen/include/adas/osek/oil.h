#pragma once
/// The OIL (OSEK Implementation Language 2.5) subset of the vECU's OSEK OS: parser, validated model and the
/// generator of the kernel's configuration tables (os_cfg.h, os_cfg.c) and of the trace names JSON
/// (docs/osek.md, "OIL").
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace adas::osek {

/// Where something was written in the OIL file (1-based).
struct oil_location {
    int line = 0; ///< line
    int column = 0; ///< column
};

/// One `NAME = value [{ sub-attributes }];` of an object.
struct oil_attribute {
    std::string name; ///< attribute name, e.g. PRIORITY
    std::string value; ///< value text: identifier, number, string contents, TRUE/FALSE, AUTO
    bool is_number = false; ///< the value is an integer literal
    std::vector<oil_attribute> children; ///< attributes in the braces after the value (AUTOSTART = TRUE { ... })
    oil_location at; ///< where the attribute name is
};

/// One `TYPE name { attributes };` inside the CPU block.
struct oil_object {
    std::string type; ///< OS, TASK, ALARM, COUNTER, RESOURCE, EVENT, ISR, APPMODE
    std::string name; ///< the object's name
    std::vector<oil_attribute> attributes; ///< its attributes in file order
    oil_location at; ///< where the type keyword is
};

/// The syntax tree of a file: the CPU block's objects (IMPLEMENTATION blocks are skipped).
struct oil_file {
    std::string path; ///< for messages
    std::string version; ///< OIL_VERSION
    std::string cpu; ///< CPU name
    std::vector<oil_object> objects; ///< in file order
};

/// Parses OIL text; throws adas::error "path:LINE:COL: error: …" on a syntax error.
oil_file parse_oil(const std::string& text, const std::string& path);
/// Reads and parses a file.
oil_file parse_oil_file(const std::string& path);

/// A task of the validated configuration.
struct task_config {
    std::string name; ///< C name (TASK(name))
    std::uint32_t priority = 0; ///< OIL PRIORITY (higher runs first)
    bool preemptive = true; ///< SCHEDULE = FULL
    std::uint32_t activation = 1; ///< ACTIVATION
    std::vector<std::string> autostart_modes; ///< AUTOSTART = TRUE { APPMODE = …; }
    std::vector<std::string> resources; ///< RESOURCE = … (standard ones, and at most one INTERNAL)
    std::vector<std::string> events; ///< EVENT = … (non-empty: an extended task)
    std::uint32_t stack_size = 4096; ///< STACKSIZE in bytes
};

/// A counter; with `timer` it is driven by an SP804 timer every `tick_us` microseconds.
struct counter_config {
    std::string name; ///< its name
    std::uint32_t maxallowedvalue = 0xFFFFFFFFu; ///< MAXALLOWEDVALUE
    std::uint32_t ticksperbase = 1; ///< TICKSPERBASE
    std::uint32_t mincycle = 1; ///< MINCYCLE
    std::optional<std::uint32_t> timer; ///< TIMER = 0…3 (a hardware counter)
    std::uint32_t tick_us = 1000; ///< TICKTIME_US
    std::uint32_t isr_priority = 1; ///< ISRPRIORITY: its timer interrupt's priority among the ISRs
};

/// An alarm and its action.
struct alarm_config {
    std::string name; ///< its name
    std::string counter; ///< COUNTER
    std::string action; ///< ACTIVATETASK, SETEVENT or ALARMCALLBACK
    std::string task; ///< the task of ACTIVATETASK / SETEVENT
    std::string event; ///< the event of SETEVENT
    std::string callback; ///< ALARMCALLBACKNAME
    std::vector<std::string> autostart_modes; ///< AUTOSTART = TRUE { APPMODE = …; }
    std::uint32_t alarmtime = 0; ///< ALARMTIME
    std::uint32_t cycletime = 0; ///< CYCLETIME
    bool absolute = false; ///< AUTOSTART TYPE = ABSOLUTE (ALARMTIME is a counter value)
};

/// A resource; its ceiling is computed from the tasks and ISRs that use it.
struct resource_config {
    std::string name; ///< its name (RES_SCHEDULER is implicit)
    bool internal = false; ///< RESOURCEPROPERTY = INTERNAL: taken by its tasks while they run, not by GetResource
};

/// An event and its mask bit(s).
struct event_config {
    std::string name; ///< its name
    std::optional<std::uint32_t> mask; ///< MASK = n; AUTO: none until allocated
};

/// An interrupt service routine of a VIC source.
struct isr_config {
    std::string name; ///< C name (ISR(name))
    std::uint32_t category = 2; ///< CATEGORY 1 or 2
    std::uint32_t priority = 1; ///< PRIORITY: higher nests into lower
    std::uint32_t source = 0; ///< SOURCE: VIC source 0…31
    std::vector<std::string> resources; ///< RESOURCE = … (category 2, standard resources)
};

/// The OS object's attributes.
struct os_config {
    std::string name = "os"; ///< its name
    bool extended = true; ///< STATUS = EXTENDED
    bool startup_hook = false, shutdown_hook = false, error_hook = false; ///< hooks
    bool pretask_hook = false, posttask_hook = false; ///< hooks
    bool trace = false; ///< TRACE = TRUE: task/ISR records on the trace port
};

/// A checked configuration, ready for the generator.
struct oil_config {
    std::string path; ///< the OIL file
    os_config os; ///< the OS object
    std::vector<std::string> appmodes; ///< OSDEFAULTAPPMODE first
    std::vector<task_config> tasks; ///< file order: the task ids
    std::vector<counter_config> counters; ///< file order
    std::vector<alarm_config> alarms; ///< file order
    std::vector<resource_config> resources; ///< RES_SCHEDULER first, then file order (internal ones too)
    std::vector<event_config> events; ///< masks allocated
    std::vector<isr_config> isrs; ///< the OIL ISRs in file order
};

/// Checks the tree (known attributes and values, references, event use, limits) and builds the model; throws
/// adas::error "path:LINE:COL: error: …" at the offending object or attribute.
oil_config validate(const oil_file& file);

/// The generated files.
struct generated_files {
    std::string header; ///< os_cfg.h: object ids as macros, task/ISR declarations
    std::string source; ///< os_cfg.c: the tables of osek/config.h
    std::string names_json; ///< ids → names of tasks and ISRs (for scripts/task_trace.py)
};

/// One ISR table entry of the kernel (OIL ISRs and counter timers), with its VIC slot.
struct isr_slot {
    std::string name; ///< ISR or counter name
    std::uint32_t category = 2; ///< 1 or 2
    std::uint32_t source = 0; ///< VIC source
    std::uint32_t slot = 0; ///< VIC vectored slot (0 = highest)
    int counter = -1; ///< counter index of a timer interrupt, else -1
    std::uint32_t priority = 0; ///< PRIORITY (ISRPRIORITY of a counter)
};

/// The kernel's ISR table: OIL ISRs by PRIORITY (highest first; ties in file order) then slot numbers.
std::vector<isr_slot> isr_slots(const oil_config& c);
/// The kernel's priority level of each task (compressed OIL priorities: 0 lowest).
std::vector<std::uint32_t> task_levels(const oil_config& c);
/// The ResourceType id of each resource of `c.resources`: the standard ones 0, 1, … (RES_SCHEDULER 0) as in the
/// kernel's table, then the internal ones (ids past the table: GetResource answers E_OS_ID).
std::vector<std::uint32_t> resource_ids(const oil_config& c);

/// Writes the tables for `c`.
generated_files generate(const oil_config& c);

} // namespace adas::osek
