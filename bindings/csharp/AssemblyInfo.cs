// Assembly metadata of Mvfit.dll, the C# package: name, version, licence (the
// project's: Apache-2.0, LICENSE at the repository root).
using System.Reflection;

[assembly: AssemblyTitle("Mvfit")]
[assembly: AssemblyDescription("C# binding of mvfit: multi-view SMPL-family body model fitting")]
[assembly: AssemblyProduct("mvfit")]
[assembly: AssemblyCopyright("Copyright the mvfit contributors. Licensed under the Apache License, Version 2.0")]
[assembly: AssemblyMetadata("License", "Apache-2.0")]
[assembly: AssemblyVersion("0.1.0")]
