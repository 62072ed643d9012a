/* Test support for running Rust-built Windows programs under Debian 12's Wine 8.0, which lacks
   bcryptprimitives.dll (Wine 9 has it). Rust's std (1.78 on) takes its random numbers, e.g. the
   HashMap seed, from ProcessPrng there. This forwards it to RtlGenRandom (advapi32's
   SystemFunction036), which Wine 8.0 has. Built by tests/python/test_platforms.py into the test's
   own Wine prefix only; the FMUs themselves do not import it (packager's export/import check). */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length)
{
    while (length > 0) {
        ULONG chunk = length > 0x10000000 ? 0x10000000 : (ULONG)length;
        if (!SystemFunction036(data, chunk))
            return FALSE;
        data += chunk;
        length -= chunk;
    }
    return TRUE;
}
