// Entry point of the C# binding tests: exit code 0 when every test passes.
using System;
using System.Collections.Generic;

namespace Mvfit.Tests
{
    public static class Program
    {
        static void Add(List<KeyValuePair<string, Action>> l, string name, Action a)
        {
            l.Add(new KeyValuePair<string, Action>(name, a));
        }

        public static int Main()
        {
            var t = new List<KeyValuePair<string, Action>>();
            Add(t, "version", CommonTests.VersionIsConsistent);
            Add(t, "bad log level", CommonTests.BadLogLevelIsInvalidArgument);
            Add(t, "errors per thread", CommonTests.ErrorsArePerThread);
            return Runner.Run(t);
        }
    }
}
