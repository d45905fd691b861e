// Quickstart: prints the library version.
using System;

public static class Quickstart
{
    public static int Main()
    {
        Console.WriteLine("mvfit " + Mvfit.Library.VersionString);
        return 0;
    }
}
