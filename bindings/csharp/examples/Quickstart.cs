// Quickstart: the embedded model, a synthetic 4-camera rig, triangulation and a
// two-stage fit of the synthetic frame.
//   mcs -target:library -out:Mvfit.dll bindings/csharp/*.cs
//   mcs -out:Quickstart.exe -r:Mvfit.dll bindings/csharp/examples/Quickstart.cs
//   LD_LIBRARY_PATH=build mono Quickstart.exe
using System;
using Mvfit;

public static class Quickstart
{
    public static int Main()
    {
        Console.WriteLine("mvfit " + Library.VersionString);
        using (Model model = Model.Default())
        {
            ModelInfo info = model.Info;
            Console.WriteLine("model '" + model.Name + "': " + info.NumVertices + " vertices, " + info.NumBetas +
                              " betas, " + info.RestHeight.ToString("F3") + " m tall");

            var truth = new BodyParams { Betas = new[] { 1.5 } };
            truth.Pose[16 * 3 + 2] = -0.8;  // left shoulder down
            truth.Pose[19 * 3 + 1] = 1.2;   // right elbow bent
            double[] joints = model.Joints(truth);

            var cams = new Camera[4];
            for (int i = 0; i < 4; i++)
            {
                double a = i * Math.PI / 2;
                cams[i] = Camera.LookAt("cam" + i, new[] { 3 * Math.Sin(a), 1.0, 3 * Math.Cos(a) },
                                        new[] { 0.0, 0, 0 }, new[] { 0.0, 1, 0 }, 1000, 1920, 1080);
            }
            using (Rig rig = Rig.FromCameras(cams))
            {
                // [view][keypoint][x, y, confidence]
                var obs = new double[4 * 24 * 3];
                for (int v = 0; v < 4; v++)
                {
                    double[] px = rig.Project(v, joints);
                    for (int k = 0; k < 24; k++)
                    {
                        obs[(v * 24 + k) * 3] = px[2 * k];
                        obs[(v * 24 + k) * 3 + 1] = px[2 * k + 1];
                        obs[(v * 24 + k) * 3 + 2] = 0.9;
                    }
                }
                Triangulation tri = Triangulate.Frame(rig, obs, 4);
                Console.WriteLine("triangulated " + tri.Count + " joints, keypoint 0 status " + tri.Info[0].Status);

                using (var fitter = new Fitter(model))
                using (FitResult r = fitter.Fit2D(rig, obs, 4))
                {
                    double[] fitted = r.Joints();
                    double err = 0;
                    for (int j = 0; j < 24; j++)
                    {
                        double s = 0;
                        for (int c = 0; c < 3; c++) s += Math.Pow(fitted[3 * j + c] - joints[3 * j + c], 2);
                        err += Math.Sqrt(s) / 24;
                    }
                    FitSummary sum = r.Summary;
                    Console.WriteLine("fit: MPJPE to truth " + (err * 1e3).ToString("F2") + " mm; stage 1 " +
                                      sum.Stage1.StatusName + ", stage 2 " + sum.Stage2.StatusName +
                                      "; beta[0] = " + r.Params.Betas[0].ToString("F2") + " (truth 1.50)");
                    if (err > 0.02) return 1;
                }
            }
        }
        try { Model.Load("/no/such/model.npz"); }
        catch (MvfitException e) { Console.WriteLine("expected error: " + e); }
        return 0;
    }
}
