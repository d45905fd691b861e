// Mvfit.Offsets.cs - shift vectors (mvfit/offsets.h): ground truth, joint maps
// and per-point offsets. A fit reports its points as one list: the J joints,
// then the layout's K keypoints ([J + K][3] flattened); an offset per point,
// in the frame of the joint the point rides on, moves the reported points to
// where a dataset annotates them (docs/offsets.md).
using System;
using System.Collections.Generic;
using System.Runtime.InteropServices;

namespace Mvfit
{
    internal sealed class TruthHandle : MvfitHandle
    {
        public TruthHandle() { }
        protected override bool ReleaseHandle() { Native.mvfit_truth_free(handle); return true; }
    }

    internal sealed class JointMapHandle : MvfitHandle
    {
        public JointMapHandle() { }
        protected override bool ReleaseHandle() { Native.mvfit_joint_map_free(handle); return true; }
    }

    internal sealed class OffsetsHandle : MvfitHandle
    {
        public OffsetsHandle() { }
        protected override bool ReleaseHandle() { Native.mvfit_offsets_free(handle); return true; }
    }

    public enum TruthFormat : int { Auto = 0, Json = 1, Csv = 2 }

    /// <summary>C struct mvfit_truth_load_options (version 1).</summary>
    [StructLayout(LayoutKind.Sequential)]
    internal struct NativeTruthLoadOptions
    {
        public uint version;
        public int format;
    }

    /// <summary>C struct mvfit_offset_samples (version 1).</summary>
    [StructLayout(LayoutKind.Sequential)]
    internal struct NativeOffsetSamples
    {
        public uint version;
        public uint reserved_;
        public UIntPtr num_frames;
        public UIntPtr num_points;
        public IntPtr poses;
        public IntPtr points;
        public UIntPtr num_truth_joints;
        public IntPtr truth_joint_names;
        public IntPtr truth;
    }

    /// <summary>C struct mvfit_offsets_learn_options (version 1).</summary>
    [StructLayout(LayoutKind.Sequential)]
    internal struct NativeLearnOptions
    {
        public uint version;
        public int median;
        public UIntPtr min_samples;
        public IntPtr note;
    }

    /// <summary>C struct mvfit_offset_info (version 1).</summary>
    [StructLayout(LayoutKind.Sequential)]
    internal struct NativeOffsetInfo
    {
        public uint version;
        public int frame_joint;
        public IntPtr point;
        [MarshalAs(UnmanagedType.ByValArray, SizeConst = 3)] public double[] offset;
        public UIntPtr samples;
        public double rms_before;
        public double rms_after;
    }

    /// <summary>3D ground truth of a take: named joints, people by id, metres.
    /// Immutable; shareable across threads.</summary>
    public sealed class Truth : IDisposable
    {
        readonly TruthHandle handle;

        Truth(TruthHandle h) { handle = h; }

        public void Dispose() { handle.Dispose(); }

        /// <summary>Reads a JSON or CSV ground-truth file (docs/offsets.md).</summary>
        public static Truth Load(string path, TruthFormat format = TruthFormat.Auto)
        {
            var o = new NativeTruthLoadOptions();
            Native.Check(Native.mvfit_truth_load_options_init(ref o, 1));
            o.format = (int)format;
            TruthHandle h;
            Native.Check(Native.mvfit_truth_load(out h, Native.Utf8z(path), ref o));
            return new Truth(h);
        }

        public string[] JointNames
        {
            get
            {
                UIntPtr n;
                Native.Check(Native.mvfit_truth_num_joints(out n, handle));
                var names = new string[(int)n.ToUInt64()];
                for (int i = 0; i < names.Length; i++)
                {
                    IntPtr p;
                    Native.Check(Native.mvfit_truth_joint_name(out p, handle, new UIntPtr((uint)i)));
                    names[i] = Native.Utf8(p);
                }
                return names;
            }
        }

        public string[] PersonIds
        {
            get
            {
                UIntPtr n;
                Native.Check(Native.mvfit_truth_num_people(out n, handle));
                var ids = new string[(int)n.ToUInt64()];
                for (int i = 0; i < ids.Length; i++)
                {
                    IntPtr p;
                    Native.Check(Native.mvfit_truth_person_id(out p, handle, new UIntPtr((uint)i)));
                    ids[i] = Native.Utf8(p);
                }
                return ids;
            }
        }

        /// <summary>Frame numbers covered: First .. End - 1, and the file's up axis ("" if none).</summary>
        public void Frames(out long first, out long end, out string up)
        {
            IntPtr u;
            Native.Check(Native.mvfit_truth_frames(out first, out end, out u, handle));
            up = Native.Utf8(u);
        }

        /// <summary>Person's joints in frame number `frame`, [J][3] flattened; NaN where
        /// not annotated, absent or outside the take.</summary>
        public double[] Points(long frame, string person)
        {
            UIntPtr n;
            byte[] id = Native.Utf8z(person);
            Native.Check(Native.mvfit_truth_points(null, UIntPtr.Zero, out n, handle, frame, id));
            var o = new double[3 * (int)n.ToUInt64()];
            Native.Check(Native.mvfit_truth_points(o, n, out n, handle, frame, id));
            return o;
        }
    }

    /// <summary>Which fitted point stands for each ground-truth joint.</summary>
    public sealed class JointMap : IDisposable
    {
        internal readonly JointMapHandle Handle;

        JointMap(JointMapHandle h) { Handle = h; }

        public void Dispose() { Handle.Dispose(); }

        /// <summary>"shelf", "shelf_pelvis_joint", "shelf_body25" (case-insensitive).</summary>
        public static JointMap Builtin(string name)
        {
            JointMapHandle h;
            Native.Check(Native.mvfit_joint_map_builtin(out h, Native.Utf8z(name)));
            return new JointMap(h);
        }

        public static string[] BuiltinNames()
        {
            var names = new List<string>();
            for (uint i = 0; ; i++)
            {
                IntPtr p = Native.mvfit_joint_map_builtin_name(new UIntPtr(i));
                if (p == IntPtr.Zero) break;
                names.Add(Native.Utf8(p));
            }
            return names.ToArray();
        }

        /// <summary>Reads a joint-map file ("mvfit-joint-map-1").</summary>
        public static JointMap Load(string path)
        {
            JointMapHandle h;
            Native.Check(Native.mvfit_joint_map_load(out h, Native.Utf8z(path)));
            return new JointMap(h);
        }

        /// <summary>Entry i maps truth[i] to pointA[i] ("joint:..." / "keypoint:..."), or to
        /// the midpoint of pointA[i] and pointB[i] when pointB and pointB[i] are not null.</summary>
        public static JointMap Create(string name, string[] truth, string[] pointA, string[] pointB = null)
        {
            if (truth == null || pointA == null) throw new ArgumentNullException(truth == null ? "truth" : "pointA");
            int n = truth.Length;
            if (pointA.Length != n || (pointB != null && pointB.Length != n))
                throw new ArgumentException("truth, pointA and pointB must have the same length");
            var allocs = new List<IntPtr>();
            try
            {
                Func<string, IntPtr> put = s =>
                {
                    if (s == null) return IntPtr.Zero;
                    byte[] b = Native.Utf8z(s);
                    IntPtr p = Marshal.AllocHGlobal(b.Length);
                    allocs.Add(p);
                    Marshal.Copy(b, 0, p, b.Length);
                    return p;
                };
                var t = new IntPtr[n];
                var a = new IntPtr[n];
                var b2 = new IntPtr[n];
                for (int i = 0; i < n; i++)
                {
                    t[i] = put(truth[i]);
                    a[i] = put(pointA[i]);
                    b2[i] = pointB == null ? IntPtr.Zero : put(pointB[i]);
                }
                JointMapHandle h;
                Native.Check(Native.mvfit_joint_map_new(out h, name == null ? null : Native.Utf8z(name), t, a, b2,
                                                        new UIntPtr((uint)n)));
                return new JointMap(h);
            }
            finally
            {
                foreach (IntPtr p in allocs) Marshal.FreeHGlobal(p);
            }
        }

        public string[] TruthNames
        {
            get
            {
                UIntPtr n;
                Native.Check(Native.mvfit_joint_map_num_entries(out n, Handle));
                var names = new string[(int)n.ToUInt64()];
                for (int i = 0; i < names.Length; i++)
                {
                    IntPtr p;
                    Native.Check(Native.mvfit_joint_map_truth_name(out p, Handle, new UIntPtr((uint)i)));
                    names[i] = Native.Utf8(p);
                }
                return names;
            }
        }

        /// <summary>The mapped points, one per entry ([entries][3] flattened), from reported
        /// points [J + K][3] (layout null when the map names no keypoint).</summary>
        public double[] Points(Layout layout, double[] points)
        {
            if (points == null || points.Length % 3 != 0) throw new ArgumentException("points must be [N][3] flattened");
            var np = new UIntPtr((uint)(points.Length / 3));
            IntPtr l = Native.LayoutPtr(layout);
            UIntPtr n;
            Native.Check(Native.mvfit_joint_map_points(null, UIntPtr.Zero, out n, Handle, l, points, np));
            var o = new double[3 * (int)n.ToUInt64()];
            Native.Check(Native.mvfit_joint_map_points(o, n, out n, Handle, l, points, np));
            GC.KeepAlive(layout);
            return o;
        }
    }

    /// <summary>One fitted frame paired with its ground truth.</summary>
    public sealed class OffsetFrame
    {
        public double[] Pose = new double[72];  // the fit's pose: the model's 3J values
        public double[] Points;                 // [J + K][3]: joints, then keypoints (NaN = missing)
        public double[] Truth;                  // [J][3] (NaN = not annotated)
    }

    public sealed class LearnOptions
    {
        public bool Median;         // component-wise median instead of the mean
        public int MinSamples = 1;  // fewer paired frames: the offset stays zero
        public string Note;         // provenance kept in the file
    }

    /// <summary>One learned offset.</summary>
    public sealed class OffsetInfo
    {
        public string Point;       // "joint:left_hip" / "keypoint:LHip"
        public int FrameJoint;     // SMPL joint whose frame Offset is in
        public double[] Offset;    // metres, that joint's local axes
        public long Samples;
        public double RmsBefore, RmsAfter;
    }

    /// <summary>Per-point offsets; immutable, shareable across threads.</summary>
    public sealed class Offsets : IDisposable
    {
        internal readonly OffsetsHandle Handle;

        Offsets(OffsetsHandle h) { Handle = h; }

        public void Dispose() { Handle.Dispose(); }

        /// <summary>Learns one offset per single-point entry of `map` (layout null when
        /// the map names no keypoint).</summary>
        public static Offsets Learn(Model model, Layout layout, JointMap map, string[] truthJointNames,
                                    OffsetFrame[] frames, LearnOptions options = null)
        {
            if (model == null || map == null || truthJointNames == null || frames == null)
                throw new ArgumentNullException("model, map, truthJointNames and frames are required");
            options = options ?? new LearnOptions();
            int numPoints = frames.Length > 0 && frames[0].Points != null ? frames[0].Points.Length / 3 : model.JointCount;
            int j = truthJointNames.Length;
            int per = model.PoseParamCount;
            var poses = new double[per * frames.Length];
            var points = new double[3 * numPoints * frames.Length];
            var truth = new double[3 * j * frames.Length];
            for (int f = 0; f < frames.Length; f++)
            {
                OffsetFrame fr = frames[f];
                if (fr.Pose == null || fr.Pose.Length != per || fr.Points == null || fr.Points.Length != 3 * numPoints ||
                    fr.Truth == null || fr.Truth.Length != 3 * j)
                    throw new ArgumentException("frame " + f + ": " + per + " pose values, " + numPoints + " points and " + j +
                                                " truth rows expected");
                Array.Copy(fr.Pose, 0, poses, per * f, per);
                Array.Copy(fr.Points, 0, points, 3 * numPoints * f, fr.Points.Length);
                Array.Copy(fr.Truth, 0, truth, 3 * j * f, fr.Truth.Length);
            }
            var pins = new List<GCHandle>();
            var allocs = new List<IntPtr>();
            try
            {
                Func<object, IntPtr> pin = obj =>
                {
                    GCHandle g = GCHandle.Alloc(obj, GCHandleType.Pinned);
                    pins.Add(g);
                    return g.AddrOfPinnedObject();
                };
                Func<string, IntPtr> put = s =>
                {
                    byte[] b = Native.Utf8z(s);
                    IntPtr p = Marshal.AllocHGlobal(b.Length);
                    allocs.Add(p);
                    Marshal.Copy(b, 0, p, b.Length);
                    return p;
                };
                var names = new IntPtr[j];
                for (int i = 0; i < j; i++) names[i] = put(truthJointNames[i]);
                var s2 = new NativeOffsetSamples();
                Native.Check(Native.mvfit_offset_samples_init(ref s2, 1));
                s2.num_frames = new UIntPtr((uint)frames.Length);
                s2.num_points = new UIntPtr((uint)numPoints);
                s2.poses = pin(poses);
                s2.points = pin(points);
                s2.num_truth_joints = new UIntPtr((uint)j);
                s2.truth_joint_names = pin(names);
                s2.truth = pin(truth);
                var o = new NativeLearnOptions();
                Native.Check(Native.mvfit_offsets_learn_options_init(ref o, 1));
                o.median = options.Median ? 1 : 0;
                o.min_samples = new UIntPtr((uint)Math.Max(0, options.MinSamples));
                o.note = options.Note == null ? IntPtr.Zero : put(options.Note);
                OffsetsHandle h;
                Native.Check(Native.mvfit_offsets_learn(out h, model.Handle, Native.LayoutPtr(layout), map.Handle, ref s2, ref o));
                GC.KeepAlive(layout);
                return new Offsets(h);
            }
            finally
            {
                foreach (GCHandle g in pins) g.Free();
                foreach (IntPtr p in allocs) Marshal.FreeHGlobal(p);
            }
        }

        /// <summary>Reads an offsets file ("mvfit-offsets-1").</summary>
        public static Offsets Load(string path)
        {
            OffsetsHandle h;
            Native.Check(Native.mvfit_offsets_load(out h, Native.Utf8z(path)));
            return new Offsets(h);
        }

        public void Save(string path)
        {
            Native.Check(Native.mvfit_offsets_save(Handle, Native.Utf8z(path)));
        }

        public int Count
        {
            get
            {
                UIntPtr n;
                Native.Check(Native.mvfit_offsets_count(out n, Handle));
                return (int)n.ToUInt64();
            }
        }

        /// <summary>The layout the keypoint offsets belong to ("" if none).</summary>
        public string LayoutName
        {
            get
            {
                IntPtr p;
                Native.Check(Native.mvfit_offsets_layout_name(out p, Handle));
                return Native.Utf8(p);
            }
        }

        public OffsetInfo Get(int index)
        {
            if (index < 0) throw new ArgumentOutOfRangeException("index");
            var i = new NativeOffsetInfo { version = 1, offset = new double[3] };
            Native.Check(Native.mvfit_offsets_get(ref i, Handle, new UIntPtr((uint)index)));
            return new OffsetInfo
            {
                Point = Native.Utf8(i.point), FrameJoint = i.frame_joint, Offset = i.offset,
                Samples = (long)i.samples.ToUInt64(), RmsBefore = i.rms_before, RmsAfter = i.rms_after
            };
        }

        /// <summary>Reported points [J + K][3] of a fit with pose `pose`, moved by the
        /// offsets (layout null when the offsets name no keypoint).</summary>
        public double[] Apply(Model model, Layout layout, double[] pose, double[] points)
        {
            if (model == null) throw new ArgumentNullException("model");
            model.CheckPose(pose, "pose");
            if (points == null || points.Length % 3 != 0) throw new ArgumentException("points must be [N][3] flattened");
            var n = new UIntPtr((uint)(points.Length / 3));
            var o = new double[points.Length];
            UIntPtr count;
            Native.Check(Native.mvfit_offsets_apply(o, n, out count, Handle, model.Handle, Native.LayoutPtr(layout), pose,
                                                    points, n));
            GC.KeepAlive(layout);
            return o;
        }
    }

    public sealed partial class FitResult
    {
        /// <summary>The J joints then the layout's keypoints with `offsets` applied
        /// ([J + K][3] flattened); layout is the fitter's, null for the joints only.</summary>
        public double[] PointsWithOffsets(Offsets offsets, Layout layout)
        {
            if (offsets == null) throw new ArgumentNullException("offsets");
            IntPtr l = Native.LayoutPtr(layout);
            UIntPtr n;
            Native.Check(Native.mvfit_offsets_apply_result(null, UIntPtr.Zero, out n, offsets.Handle, handle, l));
            var o = new double[3 * (int)n.ToUInt64()];
            Native.Check(Native.mvfit_offsets_apply_result(o, n, out n, offsets.Handle, handle, l));
            GC.KeepAlive(layout);
            return o;
        }
    }

    internal static partial class Native
    {
        /// <summary>A layout argument that may be NULL (keep `l` alive across the call).</summary>
        internal static IntPtr LayoutPtr(Layout l) { return l == null ? IntPtr.Zero : l.Handle.Ptr; }

        [DllImport(Lib)] internal static extern int mvfit_truth_load_options_init(ref NativeTruthLoadOptions o, uint version);
        [DllImport(Lib)] internal static extern int mvfit_truth_load(out TruthHandle t, byte[] path, ref NativeTruthLoadOptions o);
        [DllImport(Lib)] internal static extern void mvfit_truth_free(IntPtr t);
        [DllImport(Lib)] internal static extern int mvfit_truth_num_joints(out UIntPtr n, TruthHandle t);
        [DllImport(Lib)] internal static extern int mvfit_truth_num_people(out UIntPtr n, TruthHandle t);
        [DllImport(Lib)] internal static extern int mvfit_truth_joint_name(out IntPtr s, TruthHandle t, UIntPtr i);
        [DllImport(Lib)] internal static extern int mvfit_truth_person_id(out IntPtr s, TruthHandle t, UIntPtr i);
        [DllImport(Lib)] internal static extern int mvfit_truth_frames(out long first, out long end, out IntPtr up, TruthHandle t);
        [DllImport(Lib)] internal static extern int mvfit_truth_points([Out] double[] o, UIntPtr capacity, out UIntPtr count,
            TruthHandle t, long frame, byte[] person);
        [DllImport(Lib)] internal static extern int mvfit_joint_map_builtin(out JointMapHandle m, byte[] name);
        [DllImport(Lib)] internal static extern IntPtr mvfit_joint_map_builtin_name(UIntPtr i);
        [DllImport(Lib)] internal static extern int mvfit_joint_map_load(out JointMapHandle m, byte[] path);
        [DllImport(Lib)] internal static extern int mvfit_joint_map_new(out JointMapHandle m, byte[] name, IntPtr[] truth,
            IntPtr[] a, IntPtr[] b, UIntPtr count);
        [DllImport(Lib)] internal static extern void mvfit_joint_map_free(IntPtr m);
        [DllImport(Lib)] internal static extern int mvfit_joint_map_num_entries(out UIntPtr n, JointMapHandle m);
        [DllImport(Lib)] internal static extern int mvfit_joint_map_truth_name(out IntPtr s, JointMapHandle m, UIntPtr i);
        [DllImport(Lib)] internal static extern int mvfit_joint_map_points([Out] double[] o, UIntPtr capacity, out UIntPtr count,
            JointMapHandle m, IntPtr layout, double[] points, UIntPtr numPoints);
        [DllImport(Lib)] internal static extern int mvfit_offset_samples_init(ref NativeOffsetSamples s, uint version);
        [DllImport(Lib)] internal static extern int mvfit_offsets_learn_options_init(ref NativeLearnOptions o, uint version);
        [DllImport(Lib)] internal static extern int mvfit_offsets_learn(out OffsetsHandle o, ModelHandle model, IntPtr layout,
            JointMapHandle map, ref NativeOffsetSamples s, ref NativeLearnOptions opts);
        [DllImport(Lib)] internal static extern int mvfit_offsets_load(out OffsetsHandle o, byte[] path);
        [DllImport(Lib)] internal static extern int mvfit_offsets_save(OffsetsHandle o, byte[] path);
        [DllImport(Lib)] internal static extern void mvfit_offsets_free(IntPtr o);
        [DllImport(Lib)] internal static extern int mvfit_offsets_count(out UIntPtr n, OffsetsHandle o);
        [DllImport(Lib)] internal static extern int mvfit_offsets_layout_name(out IntPtr s, OffsetsHandle o);
        [DllImport(Lib)] internal static extern int mvfit_offsets_get(ref NativeOffsetInfo i, OffsetsHandle o, UIntPtr index);
        [DllImport(Lib)] internal static extern int mvfit_offsets_apply([Out] double[] o, UIntPtr capacity, out UIntPtr count,
            OffsetsHandle off, ModelHandle model, IntPtr layout, double[] pose, double[] points, UIntPtr numPoints);
        [DllImport(Lib)] internal static extern int mvfit_offsets_apply_result([Out] double[] o, UIntPtr capacity, out UIntPtr count,
            OffsetsHandle off, FitResultHandle r, IntPtr layout);
    }
}
