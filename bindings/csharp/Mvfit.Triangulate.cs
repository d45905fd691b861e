// Mvfit.Triangulate.cs - confidence-weighted triangulation (mvfit/triangulate.h).
// Keypoints are [view][keypoint][x, y, confidence] flattened, pixels; view v is
// camera v of the rig; confidence <= 0 means "not observed".
using System;
using System.Runtime.InteropServices;

namespace Mvfit
{
    internal sealed class TriangulatorHandle : MvfitHandle
    {
        public TriangulatorHandle() { }
        protected override bool ReleaseHandle() { Native.mvfit_triangulator_free(handle); return true; }
    }

    /// <summary>C struct mvfit_triangulate_options (version 1).</summary>
    [StructLayout(LayoutKind.Sequential)]
    internal struct NativeTriangulateOptions
    {
        public uint version;
        public int min_views;
        public double min_confidence;
        public int weighted;
        public int robust;
        public double robust_threshold_px;
        public double min_ray_angle_deg;
    }

    /// <summary>Triangulation options; a new instance holds the library's defaults.</summary>
    public sealed class TriangulateOptions
    {
        public int MinViews;
        public double MinConfidence;
        public bool Weighted;
        public bool Robust;
        public double RobustThresholdPx;
        public double MinRayAngleDeg;

        public TriangulateOptions()
        {
            var o = new NativeTriangulateOptions();
            Native.Check(Native.mvfit_triangulate_options_init(ref o, 1));
            MinViews = o.min_views;
            MinConfidence = o.min_confidence;
            Weighted = o.weighted != 0;
            Robust = o.robust != 0;
            RobustThresholdPx = o.robust_threshold_px;
            MinRayAngleDeg = o.min_ray_angle_deg;
        }

        internal NativeTriangulateOptions ToNative()
        {
            return new NativeTriangulateOptions
            {
                version = 1, min_views = MinViews, min_confidence = MinConfidence,
                weighted = Weighted ? 1 : 0, robust = Robust ? 1 : 0,
                robust_threshold_px = RobustThresholdPx, min_ray_angle_deg = MinRayAngleDeg,
            };
        }
    }

    public enum TriStatus : int { Ok = 0, Missing = 1, Degenerate = 2, BehindCamera = 3, Inconsistent = 4 }

    /// <summary>C struct mvfit_triangulated_info (32 bytes).</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct TriangulatedInfo
    {
        public double Confidence;
        public double ReprojErrorPx;
        public ulong ViewMask;
        public uint ViewsUsed;
        public TriStatus Status;
    }

    /// <summary>Points [k][x, y, z] flattened (NaN unless Ok) and per-keypoint info.</summary>
    public sealed class Triangulation
    {
        public double[] Points;
        public TriangulatedInfo[] Info;

        internal Triangulation(int k)
        {
            Points = new double[3 * k];
            Info = new TriangulatedInfo[k];
        }

        public int Count { get { return Info.Length; } }

        /// <summary>[k][x, y, z, confidence] (zeros where missing): a 3D fit's input.</summary>
        public double[] PointsWithConfidence()
        {
            var o = new double[4 * Count];
            for (int k = 0; k < Count; k++)
            {
                if (Info[k].Status != TriStatus.Ok) continue;
                for (int c = 0; c < 3; c++) o[4 * k + c] = Points[3 * k + c];
                o[4 * k + 3] = Info[k].Confidence;
            }
            return o;
        }

        internal static int KeypointsPerView(double[] keypoints, int numViews)
        {
            if (keypoints == null) throw new ArgumentNullException("keypoints");
            if (numViews <= 0 || keypoints.Length % (3 * numViews) != 0)
                throw new MvfitException(ErrorCode.Shape, keypoints.Length + " values cannot be split into " +
                                         numViews + " views of [x, y, confidence]");
            return keypoints.Length / (3 * numViews);
        }
    }

    public static class Triangulate
    {
        /// <summary>Triangulates one frame (thread-safe; allocates per call).</summary>
        public static Triangulation Frame(Rig rig, double[] keypoints, int numViews, TriangulateOptions options = null)
        {
            int k = Triangulation.KeypointsPerView(keypoints, numViews);
            var o = (options ?? new TriangulateOptions()).ToNative();
            var t = new Triangulation(k);
            var kk = new UIntPtr((uint)k);
            Native.Check(Native.mvfit_triangulate(t.Points, t.Info, kk, rig.Handle, keypoints,
                                                  new UIntPtr((uint)numViews), kk, ref o));
            return t;
        }
    }

    /// <summary>A reusable triangulator (copy of the rig + workspace). One thread at a time.</summary>
    public sealed class Triangulator : IDisposable
    {
        readonly TriangulatorHandle handle;

        public Triangulator(Rig rig, TriangulateOptions options = null)
        {
            var o = (options ?? new TriangulateOptions()).ToNative();
            Native.Check(Native.mvfit_triangulator_new(out handle, rig.Handle, ref o));
        }

        public void Dispose() { handle.Dispose(); }

        public void SetOptions(TriangulateOptions options)
        {
            var o = options.ToNative();
            Native.Check(Native.mvfit_triangulator_set_options(handle, ref o));
        }

        public Triangulation Run(double[] keypoints, int numViews)
        {
            int k = Triangulation.KeypointsPerView(keypoints, numViews);
            var t = new Triangulation(k);
            var kk = new UIntPtr((uint)k);
            Native.Check(Native.mvfit_triangulator_run(t.Points, t.Info, kk, handle, keypoints,
                                                       new UIntPtr((uint)numViews), kk));
            return t;
        }
    }

    internal static partial class Native
    {
        [DllImport(Lib)] internal static extern int mvfit_triangulate_options_init(ref NativeTriangulateOptions o, uint version);
        [DllImport(Lib)] internal static extern int mvfit_triangulate([Out] double[] points, [Out] TriangulatedInfo[] info,
            UIntPtr capacity, RigHandle rig, double[] keypoints, UIntPtr numViews, UIntPtr numKeypoints,
            ref NativeTriangulateOptions o);
        [DllImport(Lib)] internal static extern int mvfit_triangulator_new(out TriangulatorHandle tri, RigHandle rig,
            ref NativeTriangulateOptions o);
        [DllImport(Lib)] internal static extern int mvfit_triangulator_set_options(TriangulatorHandle tri,
            ref NativeTriangulateOptions o);
        [DllImport(Lib)] internal static extern int mvfit_triangulator_run([Out] double[] points, [Out] TriangulatedInfo[] info,
            UIntPtr capacity, TriangulatorHandle tri, double[] keypoints, UIntPtr numViews, UIntPtr numKeypoints);
        [DllImport(Lib)] internal static extern void mvfit_triangulator_free(IntPtr tri);
    }
}
