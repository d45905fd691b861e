// A minimal test runner: each test is a method; a failed check throws.
using System;
using System.Collections.Generic;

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
