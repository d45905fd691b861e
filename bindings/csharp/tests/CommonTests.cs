// Version, error model and logging.
using System;
using System.Threading;

namespace Mvfit.Tests
{
    public static class CommonTests
    {
        public static void VersionIsConsistent()
        {
            Version v = Library.Version;
            Check.Equal(v.Major + "." + v.Minor + "." + v.Build, Library.VersionString, "version string");
            Check.Equal(v.Major * 10000 + v.Minor * 100 + v.Build, Library.VersionNumber, "version number");
        }

        public static void BadLogLevelIsInvalidArgument()
        {
            var e = Check.Throws(ErrorCode.InvalidArgument,
                () => Library.SetLogHandler((l, m) => { }, (LogLevel)99), "log level 99");
            Check.True(e.Message.Contains("mvfit_log_set_callback"), "message names the function: " + e.Message);
            Check.True(e.Message.Contains("min_level"), "message names the argument: " + e.Message);
            Check.Equal("MVFIT_EINVAL", e.CodeName, "code name");
            Library.SetLogHandler(null, LogLevel.Warning);
        }

        public static void ErrorsArePerThread()
        {
            Check.Throws(ErrorCode.InvalidArgument,
                () => Library.SetLogHandler((l, m) => { }, (LogLevel)(-4)), "log level -4");
            int otherCode = 12345;
            var t = new Thread(() => { otherCode = LastCode(); });
            t.Start();
            t.Join();
            Check.Equal(0, otherCode, "a fresh thread has no error");
            Check.Equal((int)ErrorCode.InvalidArgument, LastCode(), "this thread keeps its error");
            Library.SetLogHandler(null, LogLevel.Warning);
        }

        static int LastCode()
        {
            // The first field of the mvfit_error struct is the code.
            return System.Runtime.InteropServices.Marshal.ReadInt32(LastErrorPtr());
        }

        [System.Runtime.InteropServices.DllImport("mvfit")]
        static extern IntPtr mvfit_error_last();
        static IntPtr LastErrorPtr() { return mvfit_error_last(); }
    }
}
