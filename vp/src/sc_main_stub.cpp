// libsystemc.so's own main() calls sc_main(), so the library references it even though our programs bring
// their own main() and drive the kernel with sc_start(). This definition satisfies the reference; it is
// compiled into every executable that links adas_vp (an INTERFACE source of adas_systemc).
#include <cstdio>

extern "C" int sc_main(int, char*[])
{
    std::fprintf(stderr, "sc_main called: this program drives SystemC from its own main()\n");
    return 1;
}
