// Mvfit.cs - C# binding of mvfit's C API: errors, version, logging, and the
// handle base class. The other areas live in Mvfit.<Area>.cs beside this file;
// all of them compile into one assembly (Mvfit.dll):
//     mcs -target:library -out:Mvfit.dll bindings/csharp/*.cs
// P/Invoke loads "mvfit" (libmvfit.so on Linux; Mvfit.dll.config maps it to the
// versioned libmvfit.so.0 for runtime-only installs).
using System;
using System.Runtime.InteropServices;

namespace Mvfit
{
    /// <summary>The pinned error codes of mvfit/common.h.</summary>
    public enum ErrorCode : int
    {
        Ok = 0,
        InvalidArgument = -1,
        OutOfMemory = -2,
        Io = -3,
        Format = -4,
        Truncated = -5,
        Missing = -6,
        Shape = -7,
        NonFinite = -8,
        Tree = -9,
        Weights = -10,
        Version = -11,
        BufferSize = -12,
        NotFound = -13,
        Degenerate = -14,
        NoData = -15,
        Solver = -16,
        Units = -17,
        Internal = -100,
    }

    /// <summary>An mvfit call failed: the code and the library's message (from
    /// mvfit_error_last() of the calling thread).</summary>
    public class MvfitException : Exception
    {
        public ErrorCode Code { get; private set; }

        public MvfitException(ErrorCode code, string message) : base(message)
        {
            Code = code;
        }

        /// <summary>The symbolic C name of the code ("MVFIT_EIO").</summary>
        public string CodeName
        {
            get { return Marshal.PtrToStringAnsi(Native.mvfit_error_code_name((int)Code)); }
        }

        public override string ToString()
        {
            return Message + " (" + CodeName + ")";
        }
    }

    /// <summary>C struct mvfit_error.</summary>
    [StructLayout(LayoutKind.Sequential)]
    internal struct NativeError
    {
        public int code;
        public int reserved_;
        public IntPtr message;
    }

    /// <summary>Log levels (mvfit_log_level).</summary>
    public enum LogLevel : int { Debug = 0, Info = 1, Warning = 2, Error = 3 }

    /// <summary>A log sink; may be called from any thread that calls into mvfit.</summary>
    public delegate void LogHandler(LogLevel level, string message);

    internal static partial class Native
    {
        internal const string Lib = "mvfit";

        [DllImport(Lib)] internal static extern IntPtr mvfit_error_last();
        [DllImport(Lib)] internal static extern void mvfit_error_clear();
        [DllImport(Lib)] internal static extern IntPtr mvfit_error_code_name(int code);
        [DllImport(Lib)] internal static extern int mvfit_version();
        [DllImport(Lib)] internal static extern IntPtr mvfit_version_string();
        [DllImport(Lib)] internal static extern void mvfit_version_parts(out int major, out int minor, out int patch);

        [UnmanagedFunctionPointer(CallingConvention.Cdecl)]
        internal delegate void LogFn(int level, IntPtr message, IntPtr payload);
        [DllImport(Lib)] internal static extern int mvfit_log_set_callback(LogFn fn, IntPtr payload, int minLevel);

        /// <summary>Throws the calling thread's last error if rc is not 0.</summary>
        internal static void Check(int rc)
        {
            if (rc == 0) return;
            throw LastError(rc);
        }

        internal static MvfitException LastError(int rc)
        {
            NativeError e = (NativeError)Marshal.PtrToStructure(mvfit_error_last(), typeof(NativeError));
            if (e.code != rc)  // the last error was not set: a library bug, still report rc
                return new MvfitException((ErrorCode)rc, "mvfit call failed with " + rc + " (no message recorded)");
            return new MvfitException((ErrorCode)e.code, Utf8(e.message));
        }

        internal static string Utf8(IntPtr p)
        {
            if (p == IntPtr.Zero) return null;
            int n = 0;
            while (Marshal.ReadByte(p, n) != 0) n++;
            byte[] b = new byte[n];
            Marshal.Copy(p, b, 0, n);
            return System.Text.Encoding.UTF8.GetString(b);
        }

        /// <summary>A NUL-terminated UTF-8 copy of s (mono marshals string as ANSI).</summary>
        internal static byte[] Utf8z(string s)
        {
            if (s == null) throw new ArgumentNullException("s");
            byte[] raw = System.Text.Encoding.UTF8.GetBytes(s);
            byte[] z = new byte[raw.Length + 1];
            Array.Copy(raw, z, raw.Length);
            return z;
        }
    }

    /// <summary>Base of every mvfit handle: owns one C object, freed exactly once.</summary>
    public abstract class MvfitHandle : SafeHandle
    {
        protected MvfitHandle() : base(IntPtr.Zero, true) { }

        public override bool IsInvalid { get { return handle == IntPtr.Zero; } }

        internal IntPtr Ptr
        {
            get
            {
                if (IsClosed || IsInvalid) throw new ObjectDisposedException(GetType().Name);
                return handle;
            }
        }
    }

    /// <summary>Library-wide queries: version and logging.</summary>
    public static class Library
    {
        /// <summary>Runtime version as major*10000 + minor*100 + patch.</summary>
        public static int VersionNumber { get { return Native.mvfit_version(); } }

        public static string VersionString
        {
            get { return Marshal.PtrToStringAnsi(Native.mvfit_version_string()); }
        }

        public static Version Version
        {
            get
            {
                int a, b, c;
                Native.mvfit_version_parts(out a, out b, out c);
                return new Version(a, b, c);
            }
        }

        // Kept alive for as long as the library may call it.
        static Native.LogFn installed;
        static LogHandler handler;

        static void Trampoline(int level, IntPtr message, IntPtr payload)
        {
            LogHandler h = handler;
            if (h == null) return;
            try { h((LogLevel)level, Native.Utf8(message)); }
            catch (Exception) { /* an exception must not unwind into C */ }
        }

        /// <summary>Routes log messages at or above minLevel to h (process-wide);
        /// null restores the default sink (warnings and errors to stderr).</summary>
        public static void SetLogHandler(LogHandler h, LogLevel minLevel)
        {
            if (h == null)
            {
                Native.Check(Native.mvfit_log_set_callback(null, IntPtr.Zero, (int)LogLevel.Warning));
                handler = null;
                return;
            }
            handler = h;
            if (installed == null) installed = Trampoline;
            Native.Check(Native.mvfit_log_set_callback(installed, IntPtr.Zero, (int)minLevel));
        }
    }
}
