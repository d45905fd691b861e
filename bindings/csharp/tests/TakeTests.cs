// Whole-take refinement through the C# binding: a noisy synthetic take of the
// embedded model refined closer to the truth; a gap; parameters and errors.
using System;

namespace Mvfit.Tests
{
    public static class TakeTests
    {
        static BodyParams Truth(int f)
        {
            double s = Math.Sin(0.25 * f);
            var p = new BodyParams { Betas = new[] { 0.5, -0.3, 0.2 }, Trans = new[] { 0.1 * Math.Sin(0.05 * f), 0.0, 0.01 * f } };
            Action<int, double, double, double> set = (j, x, y, z) => { p.Pose[3 * j] = x; p.Pose[3 * j + 1] = y; p.Pose[3 * j + 2] = z; };
            set(0, 0, 0.5, 0); set(1, -0.4 * s, 0, 0); set(2, 0.4 * s, 0, 0); set(4, 0.3 + 0.3 * s, 0, 0);
            set(16, 0, 0.3 * s, -1.1); set(17, 0, 0.3 * s, 1.1);
            return p;
        }

        static double MeanDist(double[] a, double[] b)
        {
            double s = 0;
            int n = a.Length / 3;
            for (int k = 0; k < n; k++) s += ModelTests.Dist(a, k, b, k);
            return s / n;
        }

        public static void RefinedTakeIsCloserToTheTruth()
        {
            using (var layout = Layout.Builtin("BODY_25"))
            using (var rig = Rig.FromCameras(CameraTests.RingCameras()))
            using (var fitter = new Fitter(ModelTests.Shared))
            {
                fitter.SetLayout(layout);
                using (var take = new Take(fitter, rig, new TakeOptions { Fps = 30 }))
                {
                    var rng = new Random(5);
                    const int frames = 30;
                    var truths = new double[frames][];
                    double before = 0;
                    for (int f = 0; f < frames; f++)
                    {
                        truths[f] = layout.KeypointsOn(ModelTests.Shared, Truth(f));
                        double[] obs = CameraTests.Observe(rig, truths[f], 0.9);
                        for (int i = 0; i < obs.Length; i += 3) { obs[i] += 6 * (rng.NextDouble() - 0.5); obs[i + 1] += 6 * (rng.NextDouble() - 0.5); }
                        if (f == 12) { take.AddFrame(null, null, 0); continue; }  // a lost frame
                        using (FitResult r = fitter.Fit2D(rig, obs, rig.NumCameras))
                        {
                            before += MeanDist(r.Keypoints(), truths[f]);
                            take.AddFrame(r, obs, rig.NumCameras);
                        }
                    }
                    long first, end;
                    take.Frames(out first, out end);
                    Check.True(first == 0 && end == frames, "frames held");
                    TakeSummary s = take.Refine(0, frames);
                    Check.True(s.Iterations > 0 && s.ObjectiveAfter < s.ObjectiveBefore, "the refinement lowered the objective");
                    double after = 0;
                    for (int f = 0; f < frames; f++)
                        using (FitResult r = take.Result(f))
                        {
                            if (f == 12) { Check.Equal(0, r.Summary.KeypointsUsed, "the gap has no data"); continue; }
                            after += MeanDist(r.Keypoints(), truths[f]);
                        }
                    before /= frames - 1;
                    after /= frames - 1;
                    Console.WriteLine("  take: keypoints " + (1e3 * before).ToString("F2") + " -> " + (1e3 * after).ToString("F2") + " mm");
                    Check.True(after < 0.95 * before, "refined closer to the truth");
                    double[] b = take.Betas();
                    Check.Equal(10, b.Length, "one shape");
                    using (FitResult r = take.Result(3)) Check.Near(b[0], r.Params.Betas[0], 0, "the take's shape in every frame");
                    double[] off = take.KeypointOffsets();
                    Check.Equal(75, off.Length, "25 keypoints x 3");
                    Check.True(double.IsNaN(off[1]), "the nose has no offset");
                    Check.Near(0.05, off[3 * 12 + 1], 1e-12, "LHip 5 cm up");
                    take.Release(20);
                    Check.Throws(ErrorCode.InvalidArgument, () => take.Result(5), "a released frame");
                }
            }
        }

        public static void ParamsAndErrors()
        {
            using (var fitter = new Fitter(ModelTests.Shared))
            using (var take = new Take(fitter, null))
            {
                Check.Near(1e-2, take.GetParam(TakeParam.PoseAcceleration), 0, "pose acceleration default");
                Check.Near(12, take.GetParam(TakeParam.CutSpeed), 0, "cut speed default");
                Check.Near(25, take.GetParam(TakeParam.CutTurn), 0, "cut turn default");
                take.SetParam(TakeParam.MaxIter, 5);
                Check.Near(5, take.GetParam(TakeParam.MaxIter), 0, "max iter");
                Check.Throws(ErrorCode.InvalidArgument, () => take.SetParam(TakeParam.MaxIter, 2.5), "integral");
                double lo, hi;
                Take.ParamBounds(TakeParam.ShapeBound, out lo, out hi);
                Check.True(lo == 0 && hi == 10, "bounds");
                Check.Throws(ErrorCode.InvalidArgument, () => take.AddFrame(null, new double[4 * 24 * 3], 4), "2D keypoints without a rig");
                Check.Throws(ErrorCode.InvalidArgument, () => take.Refine(0, 1), "nothing held");
                take.AddFrame(null, null, 0);
                Check.Throws(ErrorCode.NoData, () => take.Refine(0, 1), "gaps only");
            }
            try { new Take(null, null); throw new Exception("a take without a fitter"); } catch (ArgumentNullException) { }
        }
    }
}
