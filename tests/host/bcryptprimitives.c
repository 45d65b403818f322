/* A stand-in for Windows' bcryptprimitives.dll, which wine 8.0 lacks: Rust's standard library
 * imports ProcessPrng from it (Windows 10 and later have it). The platform tests put this DLL next
 * to their host executable, never into an FMU, so that wine can load the FMU's DLL. ProcessPrng
 * fills the buffer from RtlGenRandom (advapi32's SystemFunction036), which wine implements.
 */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length) {
    while (length > 0) {
        ULONG chunk = length > 0x10000000 ? 0x10000000 : (ULONG)length;
        if (!SystemFunction036(data, chunk)) return FALSE;
        data += chunk;
        length -= chunk;
    }
    return TRUE;
}
