// Fitting synthetic frames made with the embedded model.
using System;
using System.Threading;

namespace Mvfit.Tests
{
    public static class FitTests
    {
        static BodyParams Truth()
        {
            var p = new BodyParams { Betas = new[] { 0.8, -0.5, 0.3 }, Trans = new[] { 0.05, 0.02, -0.1 } };
            Action<int, double, double, double> set = (j, x, y, z) => { p.Pose[3 * j] = x; p.Pose[3 * j + 1] = y; p.Pose[3 * j + 2] = z; };
            set(0, 0.1, 0.6, 0); set(16, 0, 0, -0.9); set(17, 0, 0, 0.9);
            set(18, 0, -0.8, 0); set(19, 0, 0.6, 0); set(4, 0.7, 0, 0); set(1, -0.4, 0, 0.05);
            return p;
        }

        static double Mpjpe(double[] a, double[] b)
        {
            double s = 0;
            for (int j = 0; j < 24; j++) s += ModelTests.Dist(a, j, b, j);
            return s / 24;
        }

        public static void OptionsAndParams()
        {
            var o = new FitterOptions();
            Check.Equal(10, o.NumBetas, "num_betas default");
            Check.True(o.UseBoc && o.UseConfidence && o.WarmStart && o.RobustTriangulation, "switch defaults");
            using (var f = new Fitter(ModelTests.Shared, o))
            {
                Check.Equal(24, f.NumKeypoints, "model joints until a layout is set");
                Check.Near(100, f.GetParam(FitParam.Stage1Bone), 0, "lambda_bone");
                f.SetParam(FitParam.Stage2PosePrior, 7.5);
                Check.Near(7.5, f.GetParam(FitParam.Stage2PosePrior), 0, "set/get");
                double lo, hi;
                Fitter.ParamBounds(FitParam.UseBoc, out lo, out hi);
                Check.True(lo == 0 && hi == 1, "0/1 bounds");
                Check.Throws(ErrorCode.InvalidArgument, () => f.SetParam(FitParam.UseBoc, 2), "out of bounds");
                using (var l = Layout.Builtin("BODY_25")) f.SetLayout(l);
                Check.Equal(25, f.NumKeypoints, "BODY_25");
            }
        }

        public static void Fit2DRecoversSyntheticFrame()
        {
            Model m = ModelTests.Shared;
            double[] joints = m.Joints(Truth());
            using (Rig rig = Rig.FromCameras(CameraTests.RingCameras()))
            using (var f = new Fitter(m))
            {
                double[] obs = CameraTests.Observe(rig, joints, 0.9);
                using (FitResult r = f.Fit2D(rig, obs, 4))
                {
                    double err = Mpjpe(r.Joints(), joints);
                    FitSummary s = r.Summary;
                    Console.WriteLine("     fit 2D: MPJPE to truth " + (err * 1e3).ToString("F2") + " mm, stages " +
                                      s.Stage1.StatusName + " / " + s.Stage2.StatusName);
                    Check.True(err < 0.01, "MPJPE " + err + " m");
                    Check.True(s.Mpjpe >= 0 && s.Mpjpe < 0.01, "summary MPJPE");
                    Check.Equal(24, s.KeypointsUsed, "keypoints used");
                    // Iterations: Ipopt's and the pre-solve's (Ipopt's are 0 when the pre-solve's point passed its test).
                    Check.True(s.Stage2.Ran != 0 && s.Stage2.Iterations + s.Stage2.PresolveIterations > 0, "stage 2 ran");
                    Check.Equal(0, s.Warm, "first frame is cold");
                    BodyParams p = r.Params;
                    Check.Equal(10, p.Betas.Length, "betas");
                    Check.True(Mpjpe(m.Joints(p), r.Joints()) < 1e-9, "params reproduce the joints");
                    double[] anyPose = r.Pose();
                    Check.Equal(72, anyPose.Length, "the any-skeleton pose: 24 joints x 3");
                    for (int i = 0; i < 72; i++) Check.True(anyPose[i] == p.Pose[i], "the same pose as Params");
                    double[] rh, th, poses;
                    r.EasyMocap(out rh, out th, out poses);
                    Check.True(poses[0] == 0 && poses[1] == 0 && poses[2] == 0, "EasyMocap poses[0..2] = 0");
                    Check.Equal(p.Pose[1], rh[1], "Rh = global orientation");
                    Check.Equal(3 * m.NumVertices, r.Vertices().Length, "vertices");
                    Check.Equal(72, r.Keypoints().Length, "keypoints");
                }
                using (FitResult r2 = f.Fit2D(rig, obs, 4))
                    Check.Equal(1, r2.Summary.Warm, "second frame is warm");
            }
        }

        public static void FitFailures()
        {
            Model m = ModelTests.Shared;
            double[] joints = m.Joints(new BodyParams());
            using (Rig rig = Rig.FromCameras(CameraTests.RingCameras()))
            using (var f = new Fitter(m))
            {
                Check.Throws(ErrorCode.NoData, () => f.Fit3D(joints, new double[24]), "all missing");
                double[] obs = CameraTests.Observe(rig, joints, 0.9);
                for (int i = 24; i < 96; i++) obs[3 * i + 2] = 0;  // only view 0 sees anything
                Check.Throws(ErrorCode.NoData, () => f.Fit2D(rig, obs, 4), "one view");
                obs = CameraTests.Observe(rig, joints, 0.9);
                obs[9] = double.NaN;  // absent, as in triangulation: keypoint 3 keeps 3 views
                using (FitResult r = f.Fit2D(rig, obs, 4))
                    Check.Equal(24, r.Summary.KeypointsUsed, "NaN observation is absent");
                f.Reset();
                Check.Throws(ErrorCode.Shape, () => f.Fit3D(joints, new double[3]), "confidence count");
                var conf = new double[24];
                for (int i = 0; i < 24; i++) conf[i] = i == 22 ? 0 : 1;
                using (FitResult r = f.Fit3D(joints, conf))
                {
                    Check.Equal(23, r.Summary.KeypointsUsed, "one missing");
                    Check.True(Mpjpe(r.Joints(), joints) < 0.01, "3D fit");
                }
            }
        }

        // Four fitters on four threads share one model (fit.h allows it).
        public static void FittersInThreads()
        {
            Model m = ModelTests.Shared;
            var errs = new double[4];
            var threads = new Thread[4];
            for (int i = 0; i < 4; i++)
            {
                int t = i;
                threads[i] = new Thread(() =>
                {
                    BodyParams p = Truth();
                    p.Pose[3 * 16 + 2] = -0.5 - 0.1 * t;
                    double[] j = m.Joints(p);
                    using (Rig rig = Rig.FromCameras(CameraTests.RingCameras()))
                    using (var f = new Fitter(m))
                    using (FitResult r = f.Fit2D(rig, CameraTests.Observe(rig, j, 0.9), 4))
                        errs[t] = Mpjpe(r.Joints(), j);
                });
                threads[i].Start();
            }
            foreach (var th in threads) th.Join();
            foreach (double e in errs) Check.True(e < 0.01, "MPJPE " + e);
        }
    }
}
