// A minimal test runner: each test is a method; a failed check throws.
using System;
using System.Collections.Generic;
using System.IO;

namespace Mvfit.Tests
{
    public class CheckFailed : Exception
    {
        public CheckFailed(string m) : base(m) { }
    }

    public static class Check
    {
        public static void True(bool cond, string what)
        {
            if (!cond) throw new CheckFailed(what);
        }

        public static void Equal<T>(T expected, T actual, string what)
        {
            if (!EqualityComparer<T>.Default.Equals(expected, actual))
                throw new CheckFailed(what + ": expected " + expected + ", got " + actual);
        }

        public static void Near(double expected, double actual, double tol, string what)
        {
            if (!(Math.Abs(expected - actual) <= tol))
                throw new CheckFailed(what + ": expected " + expected + " +- " + tol + ", got " + actual);
        }

        /// <summary>f must throw an MvfitException with this code; returns it.</summary>
        public static MvfitException Throws(ErrorCode code, Action f, string what)
        {
            try { f(); }
            catch (MvfitException e)
            {
                if (e.Code != code)
                    throw new CheckFailed(what + ": expected " + code + ", got " + e.Code + " (" + e.Message + ")");
                return e;
            }
            throw new CheckFailed(what + ": expected MvfitException " + code + ", nothing thrown");
        }
    }

    /// <summary>The real data in MVFIT_SHARED_DATA (../shared/data).</summary>
    public static class SharedData
    {
        /// <summary>The path of rel (a file or folder), or null when it is absent: then
        /// the test fails if MVFIT_REQUIRE_SHARED_DATA is set (CI), else the skip is
        /// written to MVFIT_SKIP_MARKER so that ctest reports the suite Skipped.</summary>
        public static string Find(string rel, string what)
        {
            string data = Environment.GetEnvironmentVariable("MVFIT_SHARED_DATA");
            string path = data == null ? null : Path.Combine(data, rel);
            if (path != null && (File.Exists(path) || Directory.Exists(path))) return path;
            string req = Environment.GetEnvironmentVariable("MVFIT_REQUIRE_SHARED_DATA");
            if (!string.IsNullOrEmpty(req) && req != "0")
                throw new CheckFailed(what + ": " + (path ?? rel) + " is absent and MVFIT_REQUIRE_SHARED_DATA is set");
            Console.WriteLine("     SKIP: " + what + " (" + (path ?? "MVFIT_SHARED_DATA unset") + " is absent)");
            string marker = Environment.GetEnvironmentVariable("MVFIT_SKIP_MARKER");
            if (!string.IsNullOrEmpty(marker)) File.AppendAllText(marker, "C#: " + what + "\n");
            return null;
        }
    }

    public static class Runner
    {
        public static int Run(IList<KeyValuePair<string, Action>> tests)
        {
            int failed = 0;
            foreach (var t in tests)
            {
                try
                {
                    t.Value();
                    Console.WriteLine("ok   " + t.Key);
                }
                catch (Exception e)
                {
                    failed++;
                    Console.WriteLine("FAIL " + t.Key + ": " + e);
                }
            }
            Console.WriteLine((tests.Count - failed) + "/" + tests.Count + " passed");
            return failed == 0 ? 0 : 1;
        }
    }
}
