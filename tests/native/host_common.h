/* What the FMI 2.0 C hosts of the tests (host.c, checker.c) share: the FMI logger, the FMI
 * 2.0 functions of a library (loaded as host_lib.h loads it), and whether a libpython is
 * mapped into the process. HOST_NAME prefixes their messages. checker.c runs on POSIX and
 * Windows. */
#ifndef HOST_COMMON_H
#define HOST_COMMON_H

#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2FunctionTypes.h"

#include "host_lib.h"

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...)
{
    va_list ap;
    (void)env;
    fprintf(stderr, "[%s] %s (%d): ", name ? name : "?", category ? category : "", (int)status);
    va_start(ap, message);
    vfprintf(stderr, message, ap);
    va_end(ap);
    fputc('\n', stderr);
}

/* the FMU's library and the FMI 2.0 functions the hosts call */
typedef struct {
    void *lib;
    fmi2InstantiateTYPE *instantiate;
    fmi2FreeInstanceTYPE *freeInstance;
    fmi2SetupExperimentTYPE *setup;
    fmi2EnterInitializationModeTYPE *enter;
    fmi2ExitInitializationModeTYPE *exitInit;
    fmi2GetRealTYPE *getReal;
    fmi2GetIntegerTYPE *getInteger;
    fmi2GetBooleanTYPE *getBoolean;
    fmi2GetStringTYPE *getString;
    fmi2SetRealTYPE *setReal;
    fmi2SetIntegerTYPE *setInteger;
    fmi2SetBooleanTYPE *setBoolean;
    fmi2SetStringTYPE *setString;
    fmi2DoStepTYPE *doStep;
    fmi2TerminateTYPE *terminate;
    fmi2GetFMUstateTYPE *getState;
    fmi2SetFMUstateTYPE *setState;
    fmi2FreeFMUstateTYPE *freeState;
    fmi2SerializedFMUstateSizeTYPE *sizeState;
    fmi2SerializeFMUstateTYPE *serialize;
    fmi2DeSerializeFMUstateTYPE *deserialize;
} Fmi2;

/* dlopen PATH and look up every function of Fmi2 (exit 2 if one is missing); 0, or 3 if
 * the library cannot be loaded */
static int load_fmi2(const char *path, Fmi2 *f)
{
    f->lib = lib_open(path);
    if (f->lib == NULL) {
        fprintf(stderr, HOST_NAME ": dlopen failed: %s\n", lib_error());
        return 3;
    }
    f->instantiate = (fmi2InstantiateTYPE *)sym(f->lib, "fmi2Instantiate");
    f->freeInstance = (fmi2FreeInstanceTYPE *)sym(f->lib, "fmi2FreeInstance");
    f->setup = (fmi2SetupExperimentTYPE *)sym(f->lib, "fmi2SetupExperiment");
    f->enter = (fmi2EnterInitializationModeTYPE *)sym(f->lib, "fmi2EnterInitializationMode");
    f->exitInit = (fmi2ExitInitializationModeTYPE *)sym(f->lib, "fmi2ExitInitializationMode");
    f->getReal = (fmi2GetRealTYPE *)sym(f->lib, "fmi2GetReal");
    f->getInteger = (fmi2GetIntegerTYPE *)sym(f->lib, "fmi2GetInteger");
    f->getBoolean = (fmi2GetBooleanTYPE *)sym(f->lib, "fmi2GetBoolean");
    f->getString = (fmi2GetStringTYPE *)sym(f->lib, "fmi2GetString");
    f->setReal = (fmi2SetRealTYPE *)sym(f->lib, "fmi2SetReal");
    f->setInteger = (fmi2SetIntegerTYPE *)sym(f->lib, "fmi2SetInteger");
    f->setBoolean = (fmi2SetBooleanTYPE *)sym(f->lib, "fmi2SetBoolean");
    f->setString = (fmi2SetStringTYPE *)sym(f->lib, "fmi2SetString");
    f->doStep = (fmi2DoStepTYPE *)sym(f->lib, "fmi2DoStep");
    f->terminate = (fmi2TerminateTYPE *)sym(f->lib, "fmi2Terminate");
    f->getState = (fmi2GetFMUstateTYPE *)sym(f->lib, "fmi2GetFMUstate");
    f->setState = (fmi2SetFMUstateTYPE *)sym(f->lib, "fmi2SetFMUstate");
    f->freeState = (fmi2FreeFMUstateTYPE *)sym(f->lib, "fmi2FreeFMUstate");
    f->sizeState = (fmi2SerializedFMUstateSizeTYPE *)sym(f->lib, "fmi2SerializedFMUstateSize");
    f->serialize = (fmi2SerializeFMUstateTYPE *)sym(f->lib, "fmi2SerializeFMUstate");
    f->deserialize = (fmi2DeSerializeFMUstateTYPE *)sym(f->lib, "fmi2DeSerializeFMUstate");
    return 0;
}

/* 1 if a libpython is mapped into this process (Linux: /proc/self/maps; the line is
 * printed), else 0 (elsewhere: 0) */
static int python_mapped(void)
{
    char line[4096];
    FILE *f = fopen("/proc/self/maps", "r");
    int found = 0;
    if (f == NULL) return 0;
    while (fgets(line, sizeof line, f))
        if (strstr(line, "libpython")) { found = 1; fputs(line, stderr); break; }
    fclose(f);
    return found;
}

#endif
